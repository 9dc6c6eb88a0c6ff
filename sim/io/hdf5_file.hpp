#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <hdf5.h>

namespace flatchute::h5 {

//! Sets the HDF5 library up as every file of ours needs it, before its first call (File does it; a
//! direct call of the library, such as for its version, calls this first): errors reported by us with
//! the file's name, and no exit handler of the library's own (with a file whose writes failed, a full
//! disk, it crashes the process at exit: every file is closed by its Handle instead).
void use_library();

//! \brief Any HDF5 failure, with the file and object it concerns.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

//! \brief An owned HDF5 identifier, closed with the right H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    std::swap(id_, o.id_);
    std::swap(close_, o.close_);
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0 && close_) close_(id_);
  }
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

//! \brief An HDF5 file written for byte-identical reruns: no object timestamps anywhere.
//!
//! A writer creates `path + ".tmp"` and commit() renames it onto `path`, so a crash never
//! leaves a half-written file under the final name.
class File {
 public:
  static File create(const std::string& path);  //!< write; call commit() when done
  static File open(const std::string& path);    //!< read only
  ~File();
  File(File&&) = default;
  File& operator=(File&&) = default;

  void commit();  //!< flush, close and atomically rename onto the final path
  const std::string& path() const { return path_; }

  void create_group(const std::string& name);
  bool exists(const std::string& name) const;

  //! A dataset with its `units` attribute (reduced units; "1" for counts and indices).
  void write(const std::string& name, const std::string& units, const std::vector<double>& data, std::size_t columns = 1);
  void write(const std::string& name, const std::string& units, const std::vector<std::int64_t>& data,
             std::size_t columns = 1);
  std::vector<double> read_doubles(const std::string& name, std::size_t expected_columns = 1) const;
  std::vector<std::int64_t> read_ints(const std::string& name, std::size_t expected_columns = 1) const;
  //! Rows of a dataset (its first dimension).
  std::size_t rows(const std::string& name) const;

  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name, std::int64_t value);
  //! A quantity with units: the value, and beside it the string attribute `NAME_units` (an HDF5
  //! attribute cannot carry attributes of its own; h5py and ParaView list both).
  void attribute(const std::string& object, const std::string& name, double value, const std::string& units);
  std::string attribute_string(const std::string& object, const std::string& name) const;
  double attribute_double(const std::string& object, const std::string& name) const;
  std::int64_t attribute_int(const std::string& object, const std::string& name) const;
  bool has_attribute(const std::string& object, const std::string& name) const;
  //! Whether the attribute holds text (a format that changed an attribute's type reads both).
  bool attribute_is_string(const std::string& object, const std::string& name) const;

 private:
  File() = default;
  Handle file_;
  std::string path_, tmp_path_;
  bool writing_ = false;
};

}  // namespace flatchute::h5
