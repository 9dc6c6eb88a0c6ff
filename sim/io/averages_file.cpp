#include "io/averages_file.hpp"

#include <fmt/format.h>

#include "io/provenance.hpp"
#include "io/snapshot.hpp"

namespace flatchute {
namespace {

const char* moment_names[] = {"volume", "momentum_x", "momentum_y", "momentum_z", "speed2"};
const char* moment_units[] = {"D^3 (summed over the samples)", "D^3 sqrt(gD) (summed over the samples)",
                              "D^3 sqrt(gD) (summed over the samples)", "D^3 sqrt(gD) (summed over the samples)",
                              "D^3 gD (summed over the samples)"};

void write_moments(h5::File& f, const std::string& group, const MomentSums& m) {
  f.create_group(group);
  f.attribute(group, "samples", static_cast<std::int64_t>(m.snapshots));
  const std::vector<double>* arrays[] = {&m.volume, &m.momentum[0], &m.momentum[1], &m.momentum[2], &m.speed2};
  for (int a = 0; a < 5; ++a)
    f.write(group + "/" + moment_names[a], moment_units[a], *arrays[a], static_cast<std::size_t>(m.grid.ny));
}

void read_moments(const h5::File& f, const std::string& group, MomentSums& m) {
  m.snapshots = static_cast<int>(f.attribute_int(group, "samples"));
  std::vector<double>* arrays[] = {&m.volume, &m.momentum[0], &m.momentum[1], &m.momentum[2], &m.speed2};
  for (int a = 0; a < 5; ++a) {
    *arrays[a] = f.read_doubles(group + "/" + moment_names[a], static_cast<std::size_t>(m.grid.ny));
    if (arrays[a]->size() != m.grid.size())
      throw h5::Error(fmt::format("{}: '{}/{}' has {} cells, the grid it is read into {}", f.path(), group,
                                  moment_names[a], arrays[a]->size(), m.grid.size()));
  }
}

GridYZ grid_of(const Config& c) { return GridYZ(c.width, c.averaging.height, c.averaging.cell, !c.side_walls); }

}  // namespace

void write_window_sums(h5::File& f, const std::string& group, const WindowSums& s) {
  f.create_group(group);
  write_moments(f, group + "/all", s.all);
  write_moments(f, group + "/basal", s.basal);
  f.attribute(group, "wall_steps", s.wall_steps);
  f.attribute(group, "wall_bin_width", s.wall_bin_width, "D");
  for (int w = 0; w < wall_count; ++w) {
    if (s.wall_normal[w].empty()) continue;
    const std::string g = group + "/" + wall_name(w);
    f.create_group(g);
    f.write(g + "/normal_force_sum", "mg (summed over the steps)", s.wall_normal[w], 3);
    f.write(g + "/tangential_force_sum", "mg (summed over the steps)", s.wall_tangential[w], 3);
  }
}

WindowSums read_window_sums(const h5::File& f, const std::string& group, const Config& c) {
  return read_window_sums(f, group, WindowSums(grid_of(c), c.length, c.averaging.basal_height));
}

WindowSums read_window_sums(const h5::File& f, const std::string& group, WindowSums s) {
  read_moments(f, group + "/all", s.all);
  read_moments(f, group + "/basal", s.basal);
  s.wall_steps = f.attribute_int(group, "wall_steps");  // a float in format version 1
  s.wall_bin_width = f.attribute_double(group, "wall_bin_width");
  for (int w = 0; w < wall_count; ++w) {
    const std::string g = group + "/" + wall_name(w);
    if (!f.exists(g)) continue;
    s.wall_normal[w] = f.read_doubles(g + "/normal_force_sum", 3);
    s.wall_tangential[w] = f.read_doubles(g + "/tangential_force_sum", 3);
  }
  return s;
}

void write_averages(const std::string& path, const Config& c, const TimeAverages& averages,
                    const std::vector<AverageBlock>& blocks) {
  auto f = h5::File::create(path);
  write_provenance(f, "flatchute-averages", c);
  f.attribute("/", "state", std::string(TimeAverages::state_name(averages.state())));
  f.attribute("/", "window_start", averages.window_start(), "sqrt(D/g)");
  f.attribute("/", "started_steady", std::int64_t{averages.started_steady() ? 1 : 0});
  f.attribute("/", "blocks", static_cast<std::int64_t>(blocks.size()));
  const GridYZ& grid = averages.grid();
  f.attribute("/", "grid_dy", grid.dy, "D");
  f.attribute("/", "grid_dz", grid.dz, "D");
  f.attribute("/", "contents",
              std::string("per block (start, end]: Σ over samples and grains of the kernel-weighted volume V (D^3), "
                          "V v (D^3 sqrt(gD)) and V |v|^2 (D^3 gD) per (z, y) cell of the grid (rows z, columns y; "
                          "cell centres (k + 1/2) dz, (j + 1/2) dy), for all grains and for the basal layer; Σ over "
                          "steps of the grains' force on each wall per bin (mg)"));
  f.create_group("/blocks");
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::string g = fmt::format("/blocks/{:03d}", b);
    write_window_sums(f, g, blocks[b].sums);
    f.attribute(g, "start", blocks[b].start, "sqrt(D/g)");
    f.attribute(g, "end", blocks[b].end, "sqrt(D/g)");
  }
  f.commit();
}

AveragesFile read_averages(const std::string& path) {
  const auto f = h5::File::open(path);
  if (!f.has_attribute("/", "format") || f.attribute_string("/", "format") != "flatchute-averages")
    throw h5::Error(fmt::format("{}: not a flatchute averages file", path));
  AveragesFile a;
  a.config = parse_config(f.attribute_string("/", "config"), {}, path);
  a.state = f.attribute_string("/", "state");
  a.window_start = f.attribute_double("/", "window_start");
  a.started_steady = f.attribute_int("/", "started_steady") != 0;
  const std::int64_t n = f.attribute_int("/", "blocks");
  for (std::int64_t b = 0; b < n; ++b) {
    const std::string g = fmt::format("/blocks/{:03d}", b);
    a.blocks.push_back({f.attribute_double(g, "start"), f.attribute_double(g, "end"), read_window_sums(f, g, a.config)});
  }
  return a;
}

void write_averaging_state(h5::File& f, const TimeAverages& averages) {
  const TimeAverages::Saved s = averages.saved();
  f.create_group("/averaging");
  f.attribute("/averaging", "state", std::string(TimeAverages::state_name(s.state)));
  f.attribute("/averaging", "window_start", s.window_start, "sqrt(D/g)");
  f.attribute("/averaging", "started_steady", std::int64_t{s.started_steady ? 1 : 0});
  f.attribute("/averaging", "closed_blocks", static_cast<std::int64_t>(s.closed));
  write_window_sums(f, "/averaging/open_block", averages.open_block());
}

std::optional<std::pair<TimeAverages::Saved, WindowSums>> read_averaging_state(const h5::File& f, const Config& c) {
  if (!f.exists("/averaging")) return std::nullopt;
  TimeAverages::Saved s;
  // The state's name, as in averages.h5; its index in format version 1.
  s.state = f.attribute_is_string("/averaging", "state")
                ? TimeAverages::state_named(f.attribute_string("/averaging", "state"), f.path())
                : static_cast<TimeAverages::State>(f.attribute_int("/averaging", "state"));
  s.window_start = f.attribute_double("/averaging", "window_start");
  s.started_steady = f.attribute_int("/averaging", "started_steady") != 0;
  s.closed = static_cast<int>(f.attribute_int("/averaging", "closed_blocks"));
  return std::make_pair(s, read_window_sums(f, "/averaging/open_block", c));
}

}  // namespace flatchute
