#pragma once
#include <string>

#include "core/config.hpp"
#include "io/hdf5_file.hpp"

namespace flatchute {

//! The units of every number flatchute writes (reduced units of the paper).
inline const char* units_text() {
  return "reduced units: length D (mean grain diameter); mass m (mass of a grain of diameter D); "
         "time sqrt(D/g); velocity sqrt(g D); angular velocity sqrt(g/D); force m g; torque m g D; "
         "energy m g D; stress m g / D^2";
}

//! The version of our HDF5 formats (snapshot, checkpoint, averages). Version 2: every attribute with
//! units has its units beside it (`NAME_units`), counts are integers, and the checkpoint names the
//! averaging state as averages.h5 does. Readers take versions 1 and 2; the datasets are the same.
constexpr std::int64_t format_version = 2;

//! Root attributes shared by every HDF5 file: format, units, resolved config, seed, code version.
//! No wall-clock time, so that identical runs give identical bytes.
void write_provenance(h5::File& f, const std::string& format, const Config& c);

//! The same facts as comment lines ("# key: value") for the head of CSV files.
std::string provenance_comment(const std::string& format, const Config& c);

//! Code version, build flags, compiler and library versions, one "key: value" per line (--version).
std::string build_info();

}  // namespace flatchute
