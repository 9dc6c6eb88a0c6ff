#include "io/provenance.hpp"

#include <Eigen/Core>
#include <fmt/format.h>
#include <hdf5.h>
#include <toml++/toml.h>

#include "core/version.hpp"
#include "io/hdf5_file.hpp"

namespace flatchute {

void write_provenance(h5::File& f, const std::string& format, const Config& c) {
  f.attribute("/", "format", format);
  f.attribute("/", "format_version", format_version);
  f.attribute("/", "units", std::string(units_text()));
  f.attribute("/", "config", to_toml(c));
  f.attribute("/", "seed", static_cast<std::int64_t>(c.seed));
  f.attribute("/", "code_commit", std::string(code_commit()));
  f.attribute("/", "code_dirty", std::int64_t{code_dirty() ? 1 : 0});
  f.attribute("/", "engine_version", std::int64_t{engine_version});
}

std::string provenance_comment(const std::string& format, const Config& c) {
  std::string out = fmt::format("# format: {} v1\n# units: {}\n# seed: {}\n# code_commit: {}{}\n# engine_version: {}\n",
                                format, units_text(), c.seed, code_commit(), code_dirty() ? " (dirty)" : "",
                                engine_version);
  std::string toml = to_toml(c);
  std::size_t start = 0;
  for (auto nl = toml.find('\n'); nl != std::string::npos; start = nl + 1, nl = toml.find('\n', start))
    out += "# config: " + toml.substr(start, nl - start) + "\n";
  return out;
}

}  // namespace flatchute

namespace flatchute {

std::string build_info() {
  unsigned h5_major = 0, h5_minor = 0, h5_release = 0;
  h5::use_library();
  H5get_libversion(&h5_major, &h5_minor, &h5_release);
  return fmt::format(
      "code_commit: {}\ncode_dirty: {}\nengine_version: {}\nbuild_flags: {}\ncompiler: {}\nhdf5: {}.{}.{}\nfmt: {}\n"
      "eigen: {}.{}.{}\ntomlplusplus: {}.{}.{}\nopenmp: {}\n",
      code_commit(), code_dirty() ? "true" : "false", engine_version, build_flags(), compiler_id(), h5_major, h5_minor, h5_release,
      FMT_VERSION, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, TOML_LIB_MAJOR, TOML_LIB_MINOR,
      TOML_LIB_PATCH, _OPENMP);
}

}  // namespace flatchute
