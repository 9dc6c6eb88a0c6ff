#include "average/window_sums.hpp"

#include <stdexcept>

namespace flatchute {

WindowSums::WindowSums(const GridYZ& grid, double length, double basal_height_)
    : all(grid, length), basal(grid, length), basal_height(basal_height_) {}

void WindowSums::add_grain(double y, double z, double r, const double v[3]) {
  all.add_grain(y, z, r, v, weights_);
  if (z < basal_height) basal.add_grain(y, z, r, v, weights_);
}

void WindowSums::add_walls(const std::array<std::vector<double>, wall_count>& normal,
                           const std::array<std::vector<double>, wall_count>& tangential, std::int64_t steps, double scale,
                           double bin_width) {
  if (wall_steps == 0 && wall_normal[0].empty()) {
    wall_bin_width = bin_width;
    for (int w = 0; w < wall_count; ++w) {
      wall_normal[w].assign(normal[w].size(), 0.0);
      wall_tangential[w].assign(tangential[w].size(), 0.0);
    }
  }
  for (int w = 0; w < wall_count; ++w) {
    if (normal[w].size() != wall_normal[w].size() || tangential[w].size() != wall_tangential[w].size())
      throw std::runtime_error("wall forces of one run with different binnings");
    for (std::size_t k = 0; k < wall_normal[w].size(); ++k) {
      wall_normal[w][k] += normal[w][k] * scale;
      wall_tangential[w][k] += tangential[w][k] * scale;
    }
  }
  wall_steps += steps;
}

void WindowSums::merge(const WindowSums& o) {
  all.merge(o.all);
  basal.merge(o.basal);
  if (!o.wall_normal[0].empty()) add_walls(o.wall_normal, o.wall_tangential, o.wall_steps, 1.0, o.wall_bin_width);
}

double WindowSums::wall_mean(bool normal, int w, std::size_t b, int a) const {
  return (normal ? wall_normal : wall_tangential)[w][3 * b + a] / static_cast<double>(wall_steps);
}

}  // namespace flatchute
