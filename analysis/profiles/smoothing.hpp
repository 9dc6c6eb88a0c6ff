#pragma once
#include <cmath>
#include <vector>

namespace flatchute::analysis {

//! Running mean over ±half_width on a regular grid of spacing `step`: the two end cells of the
//! window count half, so the window is exactly 2·half_width wide. NaN entries are skipped; near an
//! open end the window is cut (periodic = true wraps instead).
inline std::vector<double> smooth(const std::vector<double>& v, double step, double half_width, bool periodic = false) {
  const int n = static_cast<int>(v.size());
  const int h = static_cast<int>(std::lround(half_width / step));
  std::vector<double> out(v.size(), std::nan(""));
  for (int i = 0; i < n; ++i) {
    double sum = 0, weight = 0;
    for (int d = -h; d <= h; ++d) {
      int j = i + d;
      if (periodic) j = ((j % n) + n) % n;
      else if (j < 0 || j >= n) continue;
      if (!std::isfinite(v[j])) continue;
      const double w = (h > 0 && (d == -h || d == h)) ? 0.5 : 1.0;
      sum += w * v[j];
      weight += w;
    }
    if (weight > 0 && std::isfinite(v[i])) out[i] = sum / weight;
  }
  return out;
}

//! Linear interpolation of samples v at the points x (ascending) at position x0; NaN outside.
inline double interpolate(const std::vector<double>& x, const std::vector<double>& v, double x0) {
  for (std::size_t k = 0; k + 1 < x.size(); ++k)
    if (x[k] <= x0 && x0 <= x[k + 1]) {
      const double t = (x0 - x[k]) / (x[k + 1] - x[k]);
      return (1 - t) * v[k] + t * v[k + 1];
    }
  return std::nan("");
}

}  // namespace flatchute::analysis
