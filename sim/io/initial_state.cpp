#include "io/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <fmt/format.h>

#include "average/steady_state.hpp"
#include "core/initial.hpp"
#include "integrate/simulation.hpp"
#include "io/grain_file.hpp"
#include "io/series.hpp"

namespace flatchute {
namespace {

constexpr double settle_row = 0.5;    // sqrt(D/g) between two looks at the settling pile
constexpr double longest_settle = 500;  // sqrt(D/g)

//! The grains as a fresh start: mobile ones by id, then the fixed ones by id, unwrapped x from 0 on.
Grains restarted(const Grains& g) {
  std::vector<std::size_t> order(g.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const bool fa = a >= g.mobile_count, fb = b >= g.mobile_count;
    return fa != fb ? fb : g.id[a] < g.id[b];
  });
  Grains out;
  for (std::size_t k : order)
    out.add(g.id[k], g.diameter[k], g.x[k], g.y[k], g.z[k], g.vx[k], g.vy[k], g.vz[k], g.wx[k], g.wy[k], g.wz[k]);
  out.mobile_count = g.mobile_count;
  return out;
}

}  // namespace

Grains settled(const Config& c, Grains dropped, const std::function<bool()>& stop_requested, const std::string& what,
               const std::string& instead) {
  Config level = c;
  level.angle_deg = 0;
  Simulation sim(level, std::move(dropped));
  const std::int64_t steps = std::llround(settle_row / c.dt);
  std::vector<double> t, ke, x;
  fmt::print(stderr, "settling the drop at θ = 0 until at rest ({})\n", what);
  for (;;) {
    const SeriesRow row = measure_series(sim);
    t.push_back(row.time), ke.push_back(row.kinetic_energy), x.push_back(row.mean_distance_x);
    if (at_rest(t.data(), ke.data(), x.data(), t.size(), longest_rest_interval)) break;
    if (t.size() % 20 == 1 && t.size() > 1)  // a progress line every 10 time units
      fmt::print(stderr, "settling: t = {}, kinetic energy {:.3g} mgD\n", row.time, row.kinetic_energy);
    if (row.time >= longest_settle)
      throw ConfigError(fmt::format("{}: the drop is not at rest after {} time units on a level channel (kinetic "
                                    "energy {:.3g} mgD); {}", what, longest_settle, row.kinetic_energy, instead));
    if (stop_requested && stop_requested())
      throw StoppedBeforeStart(fmt::format("stopped while settling the initial pile (t = {} of the settling, kinetic "
                                           "energy {:.3g} mgD): nothing written; the run starts afresh next time",
                                           row.time, row.kinetic_energy));
    sim.advance(steps);
  }
  fmt::print(stderr, "settled at t = {} (kinetic energy {:.3g} mgD)\n", t.back(), ke.back());
  return restarted(sim.grains());
}

void add_random_base(const Config& c, Grains& g, const std::function<bool()>& stop_requested) {
  Config pack = c;
  pack.base = BaseKind::flat, pack.initial = InitialKind::drop, pack.mass_holdup = random_base_pack_holdup;
  pack.seed = c.seed ^ random_base_salt, pack.stream_velocity = 0;
  const Grains settled_pack = settled(pack, drop_assembly(pack), stop_requested, "geometry.base = \"bumpy_random\"",
                                      "use a lattice base (\"bumpy\", \"bumpy_sparse\", \"bumpy_small\")");
  std::int64_t next_id = next_free_id(g);
  auto wrapped = [](double v, double period) { return v - period * std::floor(v / period); };
  for (std::size_t i = 0; i < settled_pack.mobile_count; ++i) {
    const double r = 0.5 * settled_pack.diameter[i];
    if (settled_pack.z[i] - r >= random_base_touch) continue;
    const double y = c.side_walls ? settled_pack.y[i] : wrapped(settled_pack.y[i], c.width);
    g.add(next_id++, settled_pack.diameter[i], wrapped(settled_pack.x[i], c.length), y, 0.0);
  }
}

Grains initial_grains(const Config& c, const std::function<bool()>& stop_requested) {
  Grains g = c.initial == InitialKind::file ? read_grain_file(c.initial_file, c) : drop_assembly(c);
  if (c.base == BaseKind::bumpy_random)
    add_random_base(c, g, stop_requested);
  else if (is_bumpy(c.base))
    add_bumpy_base(c, g);
  if (c.initial != InitialKind::settled) return g;
  Grains at_rest = settled(c, std::move(g), stop_requested);
  fmt::print(stderr, "tilted to {}°, the clock back at 0\n", c.angle_deg);
  return at_rest;
}

}  // namespace flatchute
