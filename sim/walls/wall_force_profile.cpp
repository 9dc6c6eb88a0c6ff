#include "walls/wall_force_profile.hpp"

#include <algorithm>
#include <cmath>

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

void WallForceProfile::add(const WallForceProfile& other) {
  for (int w = 0; w < wall_count; ++w)
    for (std::size_t k = 0; k < normal[w].size(); ++k)
      normal[w][k] += other.normal[w][k], tangential[w][k] += other.tangential[w][k];
  steps += other.steps;
}

void WallForceProfile::record(const FlatWalls& walls) {
  // The wall's normal axis: z for the base, y for the side walls.
  static const int normal_axis[wall_count] = {2, 1, 1};
  // Serial and in grain order: the sums are the same bytes whatever the thread count. The walls'
  // contacts are those of the walls in use (no side wall's without side walls); the base's fixed
  // grains are binned by their y, like the plane's contacts.
  walls.for_each_contact([&](const WallContact& c) {
    const double coordinate = c.wall == base_wall ? c.centre.y() : c.centre.z();
    const auto top = static_cast<long>(bins(c.wall)) - 1;
    const auto b = static_cast<std::size_t>(std::clamp(static_cast<long>(std::floor(coordinate / bin_width)), 0L, top));
    for (int a = 0; a < 3; ++a) (a == normal_axis[c.wall] ? normal : tangential)[c.wall][3 * b + a] += c.force_on_wall[a];
  });
  ++steps;
}

}  // namespace flatchute
