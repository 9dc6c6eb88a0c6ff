#include "io/window_file.hpp"

#include <fmt/format.h>

#include "io/averages_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/provenance.hpp"

namespace flatchute::analysis {

std::string window_file_options(double window, double from, bool with_last, int blocks, double cell, double height,
                                double z_basal) {
  return fmt::format("window {} from {} with_last {} blocks {} cell {} height {} z_basal {}", window, from, with_last,
                     blocks, cell, height, z_basal);
}

void write_window_file(const std::string& path, const Config& c, const WindowFile& w) {
  auto f = h5::File::create(path);
  write_provenance(f, "flatchute-window", c);
  f.attribute("/", "contents",
              std::string("the sums of an analysis window made from snapshots, per block, as in averages.h5: "
                          "Σ over the snapshots and grains of the kernel-weighted volume V (D^3), V v (D^3 sqrt(gD)) "
                          "and V |v|^2 (D^3 gD) per (z, y) cell, for all grains and the basal layer; the walls' "
                          "forces per bin summed over the steps (mg)"));
  f.attribute("/", "window_start", w.start, "sqrt(D/g)");
  f.attribute("/", "window_end", w.end, "sqrt(D/g)");
  f.attribute("/", "snapshots", static_cast<std::int64_t>(w.snapshots));
  f.attribute("/", "description", w.description);
  f.attribute("/", "options", w.options);
  f.attribute("/", "warnings", static_cast<std::int64_t>(w.warnings.size()));
  for (std::size_t k = 0; k < w.warnings.size(); ++k) f.attribute("/", fmt::format("warning_{}", k), w.warnings[k]);
  f.attribute("/", "blocks", static_cast<std::int64_t>(w.blocks.size()));
  f.create_group("/blocks");
  for (std::size_t b = 0; b < w.blocks.size(); ++b) write_window_sums(f, fmt::format("/blocks/{:03d}", b), w.blocks[b]);
  f.commit();
}

WindowFile read_window_file(const std::string& path, const std::string& options, const WindowSums& empty) {
  const auto f = h5::File::open(path);
  if (!f.has_attribute("/", "format") || f.attribute_string("/", "format") != "flatchute-window")
    throw h5::Error(fmt::format("{}: not a flatchute window file", path));
  WindowFile w;
  w.start = f.attribute_double("/", "window_start");
  w.end = f.attribute_double("/", "window_end");
  w.snapshots = static_cast<std::size_t>(f.attribute_int("/", "snapshots"));
  w.description = f.attribute_string("/", "description");
  w.options = f.attribute_string("/", "options");
  if (w.options != options)
    throw h5::Error(fmt::format("{}: its sums are of an analysis with {}, not {}: analyse the run's snapshots with "
                                "these options", path, w.options, options));
  for (std::int64_t k = 0; k < f.attribute_int("/", "warnings"); ++k)
    w.warnings.push_back(f.attribute_string("/", fmt::format("warning_{}", k)));
  for (std::int64_t b = 0; b < f.attribute_int("/", "blocks"); ++b)
    w.blocks.push_back(read_window_sums(f, fmt::format("/blocks/{:03d}", b), empty));
  return w;
}

}  // namespace flatchute::analysis
