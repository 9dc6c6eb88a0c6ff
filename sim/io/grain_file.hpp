#pragma once
#include <string>

#include "core/config.hpp"
#include "core/grains.hpp"

namespace flatchute {

//! \brief Reads a user's grains: CSV (columns by header name: diameter, x, y, z required; id, vx, vy,
//! vz, wx, wy, wz optional, default 0 / row order), HDF5 with the snapshot layout (/grains/...,
//! so any snapshot is a valid start), a LAMMPS data file named *.data or the last frame of a LAMMPS
//! text dump named *.dump (read_lammps_data, read_lammps_dump: ids less 1). Positions are checked against the channel of `c`; x (and y
//! when periodic) are wrapped into the cell. Grains overlapping each other, the base or a side wall by
//! more than start_overlap_tolerance are refused, named. Throws ConfigError naming the file, line and column.
Grains read_grain_file(const std::string& path, const Config& c);

//! The largest overlap (D) a grain file may start with: a pack at rest overlaps by ~1e-4 D, collisions in a
//! flowing state by up to ~0.005 D.
constexpr double start_overlap_tolerance = 0.02;

}  // namespace flatchute
