#include "average/sphere_weights.hpp"

#include <cmath>
#include <numbers>

namespace flatchute {

GridYZ::GridYZ(double width_, double height_, double cell, bool periodic)
    : width(width_), height(height_), periodic_y(periodic) {
  ny = std::max(1, static_cast<int>(std::lround(width / cell)));
  nz = std::max(1, static_cast<int>(std::lround(height / cell)));
  dy = width / ny;
  dz = height / nz;
}

void sphere_weights(const GridYZ& grid, double y, double z, double r, std::vector<CellWeight>& out) {
  out.clear();
  constexpr int sub = 6;
  const int j0 = static_cast<int>(std::floor((y - r) / grid.dy)), j1 = static_cast<int>(std::floor((y + r) / grid.dy));
  const int k0 = static_cast<int>(std::floor((z - r) / grid.dz)), k1 = static_cast<int>(std::floor((z + r) / grid.dz));
  double total = 0;
  struct Raw {
    int j, k;
    double v;
  };
  thread_local std::vector<Raw> raw;
  raw.clear();
  const double r2 = r * r, hy = grid.dy / sub, hz = grid.dz / sub;
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j) {
      double v = 0;
      for (int a = 0; a < sub; ++a) {
        const double dzz = k * grid.dz + (a + 0.5) * hz - z;
        for (int b = 0; b < sub; ++b) {
          const double dyy = j * grid.dy + (b + 0.5) * hy - y;
          const double c = r2 - dyy * dyy - dzz * dzz;
          if (c > 0) v += 2 * std::sqrt(c);
        }
      }
      v *= hy * hz;
      if (v > 0) raw.push_back({j, k, v}), total += v;
    }
  if (total <= 0) return;
  const double scale = 4.0 / 3.0 * std::numbers::pi * r2 * r / total;
  for (const auto& w : raw) {
    if (w.k < 0 || w.k >= grid.nz) continue;
    int j = w.j;
    if (grid.periodic_y) j = ((j % grid.ny) + grid.ny) % grid.ny;
    else if (j < 0 || j >= grid.ny) continue;  // beyond a wall: only the overlap with it, negligible
    out.push_back({grid.index(j, w.k), w.v * scale});
  }
}

}  // namespace flatchute
