#include "neighbor/spatial_sort.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace flatchute {

std::vector<std::uint32_t> spatial_order(const Grains& g, const Channel& box, double cell) {
  const std::size_t mobile = g.mobile_count;
  const auto nx = static_cast<std::int64_t>(std::max(1.0, std::floor(box.length / cell)));
  const auto ny = static_cast<std::int64_t>(std::max(1.0, std::floor(box.width / cell)));
  std::vector<std::int64_t> key(mobile);
  for (std::size_t i = 0; i < mobile; ++i) {
    const auto ix = std::clamp<std::int64_t>(static_cast<std::int64_t>(g.x[i] / box.length * nx), 0, nx - 1);
    const auto iy = std::clamp<std::int64_t>(static_cast<std::int64_t>(g.y[i] / box.width * ny), 0, ny - 1);
    const auto iz = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(g.z[i] / cell)), 0, (1 << 21) - 1);
    // y-major: the slabs of PairForces (bands in y) then hold runs of consecutive grains.
    key[i] = (iy << 42) | (iz << 21) | ix;
  }
  std::vector<std::uint32_t> order(g.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(mobile),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

}  // namespace flatchute
