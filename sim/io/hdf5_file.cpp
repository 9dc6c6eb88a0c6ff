#include "io/hdf5_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

namespace flatchute::h5 {
namespace {

Handle no_timestamps(hid_t cls) {
  Handle p(H5Pcreate(cls), H5Pclose);
  H5Pset_obj_track_times(p, 0);
  return p;
}

template <class T>
hid_t mem_type();
template <>
hid_t mem_type<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t mem_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <class T>
hid_t file_type();
template <>
hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <>
hid_t file_type<std::int64_t>() { return H5T_STD_I64LE; }

template <class T>
void write_dataset(hid_t file, const std::string& path, const std::string& name, const std::vector<T>& data,
                   std::size_t columns) {
  if (columns == 0 || data.size() % columns != 0)
    throw Error(fmt::format("{}: dataset '{}' has {} values, not a multiple of {} columns", path, name, data.size(),
                            columns));
  hsize_t dims[2] = {data.size() / columns, columns};
  Handle space(H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), H5Sclose);
  Handle dcpl = no_timestamps(H5P_DATASET_CREATE);
  if (!data.empty()) {
    // Chunks of at most 2^16 values, shuffled and deflated (the averages' empty cells and the grains'
    // smooth columns compress well), each with a Fletcher-32 checksum that every read verifies.
    hsize_t chunk[2] = {std::max<hsize_t>(1, std::min<hsize_t>(dims[0], 65536 / columns)), columns};
    H5Pset_chunk(dcpl, columns == 1 ? 1 : 2, chunk);
    H5Pset_fletcher32(dcpl);
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, 4);
  }
  Handle set(H5Dcreate2(file, name.c_str(), file_type<T>(), space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose);
  if (set.get() < 0) throw Error(fmt::format("{}: cannot create dataset '{}'", path, name));
  if (!data.empty() && H5Dwrite(set, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    throw Error(fmt::format("{}: cannot write dataset '{}'", path, name));
}

template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& path, const std::string& name, std::size_t columns) {
  Handle set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (set.get() < 0) throw Error(fmt::format("{}: dataset '{}' is missing", path, name));
  Handle space(H5Dget_space(set), H5Sclose);
  int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[2] = {0, 1};
  if (rank < 1 || rank > 2) throw Error(fmt::format("{}: dataset '{}' has rank {}, expected 1 or 2", path, name, rank));
  H5Sget_simple_extent_dims(space, dims, nullptr);
  std::size_t cols = rank == 1 ? 1 : dims[1];
  if (cols != columns)
    throw Error(fmt::format("{}: dataset '{}' has {} columns, expected {}", path, name, cols, columns));
  std::vector<T> out(dims[0] * cols);
  if (!out.empty() && H5Dread(set, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw Error(fmt::format("{}: cannot read dataset '{}': the file is damaged (its checksum does not match, or it "
                            "is truncated)", path, name));
  return out;
}

Handle open_attribute_target(hid_t file, const std::string& path, const std::string& object) {
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (obj.get() < 0) throw Error(fmt::format("{}: object '{}' is missing", path, object));
  return obj;
}

template <class T>
void write_scalar_attribute(hid_t file, const std::string& path, const std::string& object, const std::string& name,
                            T value) {
  Handle obj = open_attribute_target(file, path, object);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name.c_str(), file_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.get() < 0 || H5Awrite(attr, mem_type<T>(), &value) < 0)
    throw Error(fmt::format("{}: cannot write attribute '{}' on '{}'", path, name, object));
}

template <class T>
T read_scalar_attribute(hid_t file, const std::string& path, const std::string& object, const std::string& name) {
  Handle obj = open_attribute_target(file, path, object);
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  T value{};
  if (attr.get() < 0 || H5Aread(attr, mem_type<T>(), &value) < 0)
    throw Error(fmt::format("{}: attribute '{}' on '{}' is missing or unreadable", path, name, object));
  return value;
}

}  // namespace

void use_library() {
  static bool done = [] {
    // A file whose writes failed (a full disk) stays open in the library however it is closed, and
    // HDF5's own exit handler then crashes on it: every file is closed by its Handle instead.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // we report errors ourselves, with the file name
    return true;
  }();
  (void)done;
}

File File::create(const std::string& path) {
  use_library();
  File f;
  f.path_ = path;
  f.tmp_path_ = path + ".tmp";
  f.writing_ = true;
  Handle fcpl = no_timestamps(H5P_FILE_CREATE);
  // The 1.10 file format: its superblock, object headers and indexes carry checksums too, so that a
  // damaged file is refused wherever the damage is (the 1.8 default checksums none of them).
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110);
  f.file_ = Handle(H5Fcreate(f.tmp_path_.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose);
  if (f.file_.get() < 0) throw Error(fmt::format("cannot create HDF5 file '{}'", f.tmp_path_));
  return f;
}

File File::open(const std::string& path) {
  use_library();
  if (!std::filesystem::exists(path)) throw Error(fmt::format("HDF5 file '{}' does not exist", path));
  File f;
  f.path_ = path;
  f.file_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (f.file_.get() < 0) throw Error(fmt::format("'{}' is not a readable HDF5 file (truncated or corrupt?)", path));
  return f;
}

File::~File() {
  if (writing_ && file_.get() >= 0) {  // never committed: an error happened, drop the partial file
    file_ = Handle();
    std::remove(tmp_path_.c_str());
  }
}

void File::commit() {
  if (!writing_) throw Error(fmt::format("{}: commit() on a file opened for reading", path_));
  errno = 0;
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
    throw Error(fmt::format("cannot write '{}' ({}): '{}' is left as it was", tmp_path_,
                            errno ? std::strerror(errno) : "a full disk or an I/O error", path_));
  file_ = Handle();
  writing_ = false;
  std::error_code ec;
  std::filesystem::rename(tmp_path_, path_, ec);
  if (ec) throw Error(fmt::format("cannot rename '{}' to '{}': {}", tmp_path_, path_, ec.message()));
}

void File::create_group(const std::string& name) {
  Handle gcpl = no_timestamps(H5P_GROUP_CREATE);
  Handle g(H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose);
  if (g.get() < 0) throw Error(fmt::format("{}: cannot create group '{}'", path_, name));
}

bool File::exists(const std::string& name) const {
  // Walk the path so that a missing parent is "absent", not an error.
  std::size_t pos = 0;
  while ((pos = name.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file_, name.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0;
}

void File::write(const std::string& name, const std::string& units, const std::vector<double>& data,
                 std::size_t columns) {
  write_dataset(file_, path_, name, data, columns);
  attribute(name, "units", units);
}
void File::write(const std::string& name, const std::string& units, const std::vector<std::int64_t>& data,
                 std::size_t columns) {
  write_dataset(file_, path_, name, data, columns);
  attribute(name, "units", units);
}
std::vector<double> File::read_doubles(const std::string& name, std::size_t columns) const {
  return read_dataset<double>(file_, path_, name, columns);
}
std::vector<std::int64_t> File::read_ints(const std::string& name, std::size_t columns) const {
  return read_dataset<std::int64_t>(file_, path_, name, columns);
}

std::size_t File::rows(const std::string& name) const {
  Handle set(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (set.get() < 0) throw Error(fmt::format("{}: dataset '{}' is missing", path_, name));
  Handle space(H5Dget_space(set), H5Sclose);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  return dims[0];
}

void File::attribute(const std::string& object, const std::string& name, const std::string& value) {
  // A variable-length UTF-8 string: h5py, pandas and ParaView read it as text, not as bytes.
  Handle obj = open_attribute_target(file_, path_, object);
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* text = value.c_str();
  if (attr.get() < 0 || H5Awrite(attr, type, &text) < 0)
    throw Error(fmt::format("{}: cannot write attribute '{}' on '{}'", path_, name, object));
}
void File::attribute(const std::string& object, const std::string& name, double value) {
  write_scalar_attribute(file_, path_, object, name, value);
}
void File::attribute(const std::string& object, const std::string& name, std::int64_t value) {
  write_scalar_attribute(file_, path_, object, name, value);
}
void File::attribute(const std::string& object, const std::string& name, double value, const std::string& units) {
  attribute(object, name, value);
  attribute(object, name + "_units", units);
}

std::string File::attribute_string(const std::string& object, const std::string& name) const {
  Handle obj = open_attribute_target(file_, path_, object);
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (attr.get() < 0) throw Error(fmt::format("{}: attribute '{}' on '{}' is missing", path_, name, object));
  Handle type(H5Aget_type(attr), H5Tclose);
  if (H5Tget_class(type) != H5T_STRING)
    throw Error(fmt::format("{}: attribute '{}' on '{}' is not a string", path_, name, object));
  if (H5Tis_variable_str(type) > 0) {
    Handle space(H5Aget_space(attr), H5Sclose);
    char* text = nullptr;
    if (H5Aread(attr, type, &text) < 0)
      throw Error(fmt::format("{}: cannot read attribute '{}' on '{}'", path_, name, object));
    std::string out = text ? text : "";
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, &text);
    return out;
  }
  // Fixed-length strings: the files of earlier versions.
  std::string out(H5Tget_size(type), '\0');
  Handle mem(H5Tcopy(type), H5Tclose);
  if (H5Aread(attr, mem, out.data()) < 0)
    throw Error(fmt::format("{}: cannot read attribute '{}' on '{}'", path_, name, object));
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}
double File::attribute_double(const std::string& object, const std::string& name) const {
  return read_scalar_attribute<double>(file_, path_, object, name);
}
std::int64_t File::attribute_int(const std::string& object, const std::string& name) const {
  return read_scalar_attribute<std::int64_t>(file_, path_, object, name);
}
bool File::attribute_is_string(const std::string& object, const std::string& name) const {
  Handle obj = open_attribute_target(file_, path_, object);
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (attr.get() < 0) throw Error(fmt::format("{}: attribute '{}' on '{}' is missing", path_, name, object));
  Handle type(H5Aget_type(attr), H5Tclose);
  return H5Tget_class(type) == H5T_STRING;
}
bool File::has_attribute(const std::string& object, const std::string& name) const {
  return exists(object) || object == "/" ? H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0
                                         : false;
}

}  // namespace flatchute::h5
