#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include "core/version.hpp"
#include "integrate/simulation.hpp"
#include "io/averages_file.hpp"
#include "io/contact_histories.hpp"
#include "io/hdf5_file.hpp"
#include "io/provenance.hpp"
#include "io/snapshot.hpp"

namespace flatchute {
namespace {

std::vector<double> interleave(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c) {
  std::vector<double> out;
  out.reserve(3 * a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out.insert(out.end(), {a[i], b[i], c[i]});
  return out;
}

void split(const std::vector<double>& in, std::vector<double>& a, std::vector<double>& b, std::vector<double>& c) {
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = in[3 * i], b[i] = in[3 * i + 1], c[i] = in[3 * i + 2];
}

void write_grains(h5::File& f, const Grains& g) {
  f.create_group("/grains");
  f.write("/grains/id", "1", g.id);
  f.write("/grains/diameter", "D", g.diameter);
  f.write("/grains/position", "D", interleave(g.x, g.y, g.z), 3);
  f.write("/grains/velocity", "sqrt(gD)", interleave(g.vx, g.vy, g.vz), 3);
  f.write("/grains/angular_velocity", "sqrt(g/D)", interleave(g.wx, g.wy, g.wz), 3);
  f.write("/grains/force", "mg", interleave(g.fx, g.fy, g.fz), 3);
  f.write("/grains/torque", "mgD", interleave(g.tx, g.ty, g.tz), 3);
  std::vector<std::int64_t> images;
  for (std::size_t i = 0; i < g.size(); ++i) images.insert(images.end(), {g.image_x[i], g.image_y[i]});
  f.write("/grains/image", "1 (periods crossed along x, y)", images, 2);
  f.write("/grains/x_start", "D", g.x_start);
}

Grains read_grains(h5::File& f) {
  Grains g;
  auto id = f.read_ints("/grains/id");
  auto d = f.read_doubles("/grains/diameter");
  const std::size_t n = id.size();
  for (std::size_t i = 0; i < n; ++i) g.add(id[i], d[i], 0, 0, 0);
  g.mobile_count = static_cast<std::size_t>(f.attribute_int("/", "mobile_count"));
  split(f.read_doubles("/grains/position", 3), g.x, g.y, g.z);
  split(f.read_doubles("/grains/velocity", 3), g.vx, g.vy, g.vz);
  split(f.read_doubles("/grains/angular_velocity", 3), g.wx, g.wy, g.wz);
  split(f.read_doubles("/grains/force", 3), g.fx, g.fy, g.fz);
  split(f.read_doubles("/grains/torque", 3), g.tx, g.ty, g.tz);
  auto images = f.read_ints("/grains/image", 2);
  for (std::size_t i = 0; i < n; ++i) g.image_x[i] = images[2 * i], g.image_y[i] = images[2 * i + 1];
  g.x_start = f.read_doubles("/grains/x_start");
  return g;
}

//! The history of the touching pair and wall contacts (the others have none), and where the neighbour
//! list was built: what a resumed run needs to take the same steps.
void write_contacts(h5::File& f, const Simulation& sim) {
  const VerletList& list = sim.neighbours();
  f.create_group("/neighbours");
  f.write("/neighbours/reference_position", "D", interleave(list.reference_x(), list.reference_y(), list.reference_z()), 3);
  f.attribute("/neighbours", "last_reordering_step", sim.last_reordering());
  std::vector<std::int64_t> pairs;
  std::vector<ContactHistory> histories;
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i)
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k)
      if (list.touching[k]) pairs.insert(pairs.end(), {i, list.partner[k]}), histories.push_back(list.history[k]);
  f.create_group("/contacts");
  f.write("/contacts/pairs", "1 (grain indices)", pairs, 2);
  write_histories(f, "/contacts", histories);
  for (int w = 0; w < wall_count; ++w) {
    std::vector<std::int64_t> grains;
    std::vector<ContactHistory> on_wall;
    for (std::size_t i = 0; i < sim.grains().mobile_count; ++i)
      if (sim.walls().touching[w][i]) grains.push_back(static_cast<std::int64_t>(i)), on_wall.push_back(sim.walls().history[w][i]);
    const std::string group = std::string("/contacts/") + wall_name(w);
    f.create_group(group);
    f.write(group + "/grain", "1 (grain index)", grains);
    write_histories(f, group, on_wall);
  }
}

Simulation::Restored read_neighbour_reference(h5::File& f, std::size_t n, const std::string& path) {
  if (!f.exists("/neighbours/reference_position"))
    throw h5::Error(fmt::format("{}: written by an older flatchute (no /neighbours/reference_position), which this "
                                "version cannot continue bit for bit; rerun without --resume", path));
  if (!f.has_attribute("/neighbours", "last_reordering_step"))
    throw h5::Error(fmt::format("{}: written by an older flatchute (no last_reordering_step on /neighbours), which "
                                "this version cannot continue bit for bit; rerun without --resume", path));
  Simulation::Restored restored;
  restored.last_reordering = f.attribute_int("/neighbours", "last_reordering_step");
  for (auto* a : {&restored.list_x, &restored.list_y, &restored.list_z}) a->resize(n);
  split(f.read_doubles("/neighbours/reference_position", 3), restored.list_x, restored.list_y, restored.list_z);
  return restored;
}

void read_contacts(h5::File& f, Simulation& sim, const std::string& path) {
  VerletList& list = sim.neighbours_for_restore();
  auto pairs = f.read_ints("/contacts/pairs", 2);
  const auto histories = read_histories<ContactHistory>(f, "/contacts", pairs.size() / 2, path);
  for (std::size_t p = 0; p < pairs.size() / 2; ++p) {
    auto k = list.find(static_cast<std::uint32_t>(pairs[2 * p]), static_cast<std::uint32_t>(pairs[2 * p + 1]));
    if (k < 0)
      throw h5::Error(fmt::format("{}: contact ({}, {}) is touching but the grains are not neighbours", path,
                                  pairs[2 * p], pairs[2 * p + 1]));
    list.history[k] = histories[p];
    list.touching[k] = 1;
  }
  FlatWalls& walls = sim.walls_for_restore();
  for (int w = 0; w < wall_count; ++w) {
    const std::string group = std::string("/contacts/") + wall_name(w);
    auto grains = f.read_ints(group + "/grain");
    const auto on_wall = read_histories<ContactHistory>(f, group, grains.size(), path);
    for (std::size_t q = 0; q < grains.size(); ++q) {
      walls.history[w][grains[q]] = on_wall[q];
      walls.touching[w][grains[q]] = 1;
    }
  }
}

//! The wall forces summed since the last snapshot, so that the next snapshot's are as without a stop.
void write_snapshot_walls(h5::File& f, const WallForceProfile& walls) {
  f.create_group("/snapshot_walls");
  f.attribute("/snapshot_walls", "steps", walls.steps);
  for (int w = 0; w < wall_count; ++w) {
    const std::string g = std::string("/snapshot_walls/") + wall_name(w);
    f.create_group(g);
    f.write(g + "/normal_force_sum", "mg (summed over the steps)", walls.normal[w], 3);
    f.write(g + "/tangential_force_sum", "mg (summed over the steps)", walls.tangential[w], 3);
  }
}

WallForceProfile read_snapshot_walls(h5::File& f, const Config& config, const std::string& path) {
  WallForceProfile p(config.width, config.wall_bin_width, config.wall_bin_height);
  p.steps = f.attribute_int("/snapshot_walls", "steps");
  for (int w = 0; w < wall_count; ++w) {
    const std::string g = std::string("/snapshot_walls/") + wall_name(w);
    p.normal[w] = f.read_doubles(g + "/normal_force_sum", 3);
    p.tangential[w] = f.read_doubles(g + "/tangential_force_sum", 3);
    if (p.normal[w].size() != 3 * p.bins(w))
      throw h5::Error(fmt::format("{}: '{}' has another binning than the config's", path, g));
  }
  return p;
}

//! A run may be extended, and one that stopped or completed its window may go on past it (to see that
//! a pile at rest stays at rest): neither changes a step. Anything else would change the physics.
void refuse_other_config(const std::string& stored_toml, const Config& config, const std::string& path) {
  Config stored = parse_config(stored_toml, {}, path);
  stored.duration = config.duration;
  stored.stop_when_averaged = config.stop_when_averaged;
  const auto keys = differing_keys(stored, config);
  if (keys.empty()) return;
  std::string list;
  for (const auto& k : keys) list += "\n  " + k;
  throw ConfigError(fmt::format("{}: the checkpoint was written with another configuration; --resume needs the same "
                                "config (only run.duration and run.stop_when_averaged may change). The requested config has:{}", path, list));
}

//! A run goes on with the engine it started with: another engine version takes other steps, and the run
//! would be two engines' halves (docs/reproducibility.md). Checkpoints written before the version was
//! recorded are of version 1.
void refuse_other_engine(const h5::File& f, const std::string& path) {
  const std::int64_t written = f.has_attribute("/", "engine_version") ? f.attribute_int("/", "engine_version") : 1;
  if (written == engine_version) return;
  const std::string code = f.has_attribute("/", "code_commit") ? f.attribute_string("/", "code_commit") : "not recorded";
  throw ConfigError(fmt::format("{}: written by engine version {} (code {}), and this build is engine version {}, whose "
                                "steps differ: the run cannot go on bit for bit. Resume it with a build of the commit its series.csv "
                                "names (engine version {}), or rerun it without --resume",
                                path, written, code, engine_version, written));
}

}  // namespace

void write_checkpoint(const std::string& path, const Simulation& sim, std::int64_t series_bytes,
                      const TimeAverages* averages, const WallForceProfile* snapshot_walls) {
  auto f = h5::File::create(path);
  write_provenance(f, "flatchute-checkpoint", sim.config());
  f.attribute("/", "step", sim.step_index());
  f.attribute("/", "series_bytes", series_bytes);
  f.attribute("/", "mobile_count", static_cast<std::int64_t>(sim.grains().mobile_count));
  write_grains(f, sim.grains());
  write_contacts(f, sim);
  if (averages && averages->enabled()) write_averaging_state(f, *averages);
  if (snapshot_walls && snapshot_walls->steps > 0) write_snapshot_walls(f, *snapshot_walls);
  f.commit();
}

Restart read_checkpoint(const std::string& path, const Config& config, Schedule schedule) {
  auto f = h5::File::open(path);
  if (!f.has_attribute("/", "format") || f.attribute_string("/", "format") != "flatchute-checkpoint")
    throw h5::Error(fmt::format("{}: not a flatchute checkpoint", path));
  refuse_other_engine(f, path);
  Restart r;
  r.config_toml = f.attribute_string("/", "config");
  refuse_other_config(r.config_toml, config, path);
  const std::int64_t step = f.attribute_int("/", "step");
  r.series_bytes = f.attribute_int("/", "series_bytes");
  Grains g = read_grains(f);
  Simulation::Restored restored = read_neighbour_reference(f, g.size(), path);
  r.simulation = std::make_unique<Simulation>(config, std::move(g), step, restored, schedule);
  read_contacts(f, *r.simulation, path);
  r.averaging = read_averaging_state(f, config);
  if (f.exists("/snapshot_walls")) r.snapshot_walls = read_snapshot_walls(f, config, path);
  return r;
}

}  // namespace flatchute
