#include "io/snapshot.hpp"

#include <fmt/format.h>

#include "integrate/simulation.hpp"
#include "io/hdf5_file.hpp"
#include "io/provenance.hpp"
#include "walls/wall_force_profile.hpp"

namespace flatchute {

const char* wall_name(int wall) {
  static const char* names[wall_count] = {"base", "left", "right"};
  return names[wall];
}

Snapshot make_snapshot(const Simulation& sim, const WallForceProfile& walls) {
  const Grains& g = sim.grains();
  Snapshot s;
  s.step = sim.step_index();
  s.time = sim.time();
  s.config_toml = to_toml(sim.config());
  for (std::size_t i = 0; i < g.size(); ++i) {
    const bool mobile = i < g.mobile_count;
    (mobile ? s.diameter : s.base_grain_diameter).push_back(g.diameter[i]);
    auto& pos = mobile ? s.position : s.base_grain_position;
    pos.insert(pos.end(), {g.x[i], g.y[i], g.z[i]});
    if (!mobile) continue;
    s.id.push_back(g.id[i]);
    s.velocity.insert(s.velocity.end(), {g.vx[i], g.vy[i], g.vz[i]});
    s.angular_velocity.insert(s.angular_velocity.end(), {g.wx[i], g.wy[i], g.wz[i]});
  }
  s.wall_bin_width = walls.bin_width;
  s.wall_steps = walls.steps;
  for (int w = 0; w < wall_count; ++w) {
    const double scale = walls.steps > 0 ? 1.0 / static_cast<double>(walls.steps) : 0.0;
    for (double f : walls.normal[w]) s.wall_normal[w].push_back(f * scale);
    for (double f : walls.tangential[w]) s.wall_tangential[w].push_back(f * scale);
  }
  return s;
}

void write_snapshot(const std::string& path, const Snapshot& s, const Config& c) {
  auto f = h5::File::create(path);
  write_provenance(f, "flatchute-snapshot", c);
  f.attribute("/", "step", s.step);
  f.attribute("/", "time", s.time, "sqrt(D/g)");
  f.create_group("/grains");
  f.write("/grains/id", "1", s.id);
  f.write("/grains/diameter", "D", s.diameter);
  f.write("/grains/position", "D", s.position, 3);
  f.write("/grains/velocity", "sqrt(gD)", s.velocity, 3);
  f.write("/grains/angular_velocity", "sqrt(g/D)", s.angular_velocity, 3);
  if (!s.base_grain_diameter.empty()) {
    f.create_group("/base_grains");
    f.write("/base_grains/diameter", "D", s.base_grain_diameter);
    f.write("/base_grains/position", "D", s.base_grain_position, 3);
  }
  f.create_group("/walls");
  f.attribute("/walls", "bin_width", s.wall_bin_width, "D");
  f.attribute("/walls", "steps_averaged", s.wall_steps);
  for (int w = 0; w < wall_count; ++w) {
    const std::string g = std::string("/walls/") + wall_name(w);
    f.create_group(g);
    f.attribute(g, "binned_along", std::string(w == base_wall ? "y" : "z"));
    f.write(g + "/normal_force", "mg (mean over the interval)", s.wall_normal[w], 3);
    f.write(g + "/tangential_force", "mg (mean over the interval)", s.wall_tangential[w], 3);
  }
  f.commit();
}

Snapshot read_snapshot(const std::string& path) {
  auto f = h5::File::open(path);
  if (!f.has_attribute("/", "format") || f.attribute_string("/", "format") != "flatchute-snapshot")
    throw h5::Error(fmt::format("{}: not a flatchute snapshot (root attribute 'format' is not 'flatchute-snapshot')", path));
  const std::int64_t version = f.attribute_int("/", "format_version");
  if (version < 1 || version > format_version)
    throw h5::Error(fmt::format("{}: snapshot format version {} is not supported (this reader knows versions 1 to {})",
                                path, version, format_version));
  Snapshot s;
  s.step = f.attribute_int("/", "step");
  s.time = f.attribute_double("/", "time");
  s.config_toml = f.attribute_string("/", "config");
  s.id = f.read_ints("/grains/id");
  s.diameter = f.read_doubles("/grains/diameter");
  s.position = f.read_doubles("/grains/position", 3);
  s.velocity = f.read_doubles("/grains/velocity", 3);
  s.angular_velocity = f.read_doubles("/grains/angular_velocity", 3);
  const std::size_t n = s.id.size();
  if (s.diameter.size() != n || s.position.size() != 3 * n || s.velocity.size() != 3 * n ||
      s.angular_velocity.size() != 3 * n)
    throw h5::Error(fmt::format("{}: the /grains datasets have different numbers of rows", path));
  if (f.exists("/base_grains")) {
    s.base_grain_diameter = f.read_doubles("/base_grains/diameter");
    s.base_grain_position = f.read_doubles("/base_grains/position", 3);
  }
  s.wall_bin_width = f.attribute_double("/walls", "bin_width");
  s.wall_steps = f.attribute_int("/walls", "steps_averaged");
  for (int w = 0; w < wall_count; ++w) {
    const std::string g = std::string("/walls/") + wall_name(w);
    s.wall_normal[w] = f.read_doubles(g + "/normal_force", 3);
    s.wall_tangential[w] = f.read_doubles(g + "/tangential_force", 3);
  }
  return s;
}

}  // namespace flatchute
