#include "walls/wall_force_profile.hpp"

#include <algorithm>
#include <cmath>

#include "integrate/simulation.hpp"

namespace flatchute {

WallForceProfile::WallForceProfile(double width, double bin_width_, double side_height)
    : bin_width(bin_width_),
      side_bins(static_cast<std::size_t>(std::ceil(side_height / bin_width_))),
      base_bins(static_cast<std::size_t>(std::ceil(width / bin_width_))) {
  reset();
}

void WallForceProfile::reset() {
  for (int w = 0; w < wall_count; ++w) {
    normal[w].assign(3 * bins(w), 0.0);
    tangential[w].assign(3 * bins(w), 0.0);
  }
  steps = 0;
}

void WallForceProfile::record(const Simulation& sim) {
  const Grains& g = sim.positions_and_forces();
  const FlatWalls& walls = sim.walls();
  // The wall's normal axis: z for the base, y for the side walls.
  static const int normal_axis[wall_count] = {2, 1, 1};
  auto add = [&](int w, double coordinate, const Vec3& f) {
    const auto top = static_cast<long>(bins(w)) - 1;
    const auto b = static_cast<std::size_t>(std::clamp(static_cast<long>(std::floor(coordinate / bin_width)), 0L, top));
    for (int a = 0; a < 3; ++a) (a == normal_axis[w] ? normal : tangential)[w][3 * b + a] += f[a];
  };
  // Serial and in grain order: the sums are the same bytes whatever the thread count. The walls'
  // contacts are those of the walls in use (no side wall's without side walls).
  walls.for_each_contact([&](const WallContact& c) {
    add(c.wall, c.wall == base_wall ? c.centre.y() : c.centre.z(), c.force_on_wall);
  });
  for (std::size_t i = g.mobile_count; i < g.size(); ++i)  // fixed grains of a bumpy base
    add(base_wall, g.y[i], Vec3(g.fx[i], g.fy[i], g.fz[i]));
  ++steps;
}

}  // namespace flatchute
