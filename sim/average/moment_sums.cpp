#include "average/moment_sums.hpp"

#include <cmath>
#include <stdexcept>

namespace flatchute {

MomentSums::MomentSums(const GridYZ& g, double length_) : grid(g), length(length_) {
  volume.assign(grid.size(), 0.0);
  for (auto& m : momentum) m.assign(grid.size(), 0.0);
  speed2.assign(grid.size(), 0.0);
}

void MomentSums::add_grain(double y, double z, double r, const double v[3], std::vector<CellWeight>& weights) {
  sphere_weights(grid, y, z, r, weights);
  const double v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  for (const auto& cw : weights) {
    volume[cw.cell] += cw.volume;
    for (int a = 0; a < 3; ++a) momentum[a][cw.cell] += cw.volume * v[a];
    speed2[cw.cell] += cw.volume * v2;
  }
}

void MomentSums::merge(const MomentSums& o) {
  if (o.grid.size() != grid.size()) throw std::logic_error("MomentSums::merge: grids differ");
  for (std::size_t c = 0; c < grid.size(); ++c) {
    volume[c] += o.volume[c];
    for (int a = 0; a < 3; ++a) momentum[a][c] += o.momentum[a][c];
    speed2[c] += o.speed2[c];
  }
  snapshots += o.snapshots;
}

double MomentSums::packing_fraction(std::size_t c) const {
  return snapshots > 0 ? volume[c] / (snapshots * length * grid.dy * grid.dz) : std::nan("");
}

double MomentSums::velocity(std::size_t c, int axis) const {
  return volume[c] > 0 ? momentum[axis][c] / volume[c] : std::nan("");
}

double MomentSums::temperature(std::size_t c) const {
  if (!(volume[c] > 0)) return std::nan("");
  double mean2 = 0;
  for (int a = 0; a < 3; ++a) mean2 += std::pow(velocity(c, a), 2);
  return 0.5 * (speed2[c] / volume[c] - mean2);
}

}  // namespace flatchute
