#include "io/provenance.hpp"

#include <fmt/format.h>

#include "core/version.hpp"

namespace flatchute {

void write_provenance(h5::File& f, const std::string& format, const Config& c) {
  f.attribute("/", "format", format);
  f.attribute("/", "format_version", std::int64_t{1});
  f.attribute("/", "units", std::string(units_text()));
  f.attribute("/", "config", to_toml(c));
  f.attribute("/", "seed", static_cast<std::int64_t>(c.seed));
  f.attribute("/", "code_commit", std::string(code_commit()));
  f.attribute("/", "code_dirty", std::int64_t{code_dirty() ? 1 : 0});
}

std::string provenance_comment(const std::string& format, const Config& c) {
  std::string out = fmt::format("# format: {} v1\n# units: {}\n# seed: {}\n# code_commit: {}{}\n", format,
                                units_text(), c.seed, code_commit(), code_dirty() ? " (dirty)" : "");
  std::string toml = to_toml(c);
  std::size_t start = 0;
  for (auto nl = toml.find('\n'); nl != std::string::npos; start = nl + 1, nl = toml.find('\n', start))
    out += "# config: " + toml.substr(start, nl - start) + "\n";
  return out;
}

}  // namespace flatchute
