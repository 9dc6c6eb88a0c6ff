#include "fit/bagnold.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace flatchute::analysis {

double bagnold_shape(double z_prime, double h_prime) {
  const double zc = std::clamp(z_prime, 0.0, h_prime);
  return std::pow(h_prime, 1.5) - std::pow(h_prime - zc, 1.5);
}

BagnoldFit fit_bagnold(const std::vector<double>& z, const std::vector<double>& vx, double h_p, double z0) {
  if (!std::isfinite(h_p) || !(h_p > z0))
    throw FitError(fmt::format("Bagnold fit: H_p = {} must be finite and above z0 = {}", h_p, z0));
  const double h_prime = h_p - z0;
  std::vector<double> x, y;
  for (std::size_t k = 0; k < z.size(); ++k)
    if (z[k] >= z0 && z[k] <= h_p && std::isfinite(vx[k])) x.push_back(z[k] - z0), y.push_back(vx[k]);
  check_fit_input("Bagnold fit", x, y, {}, 2);
  // V_x(z) = V_s + A · shape(z'), parameters (A, V_s).
  Model m{[h_prime](double zp, const std::vector<double>& p) { return p[1] + p[0] * bagnold_shape(zp, h_prime); },
          [h_prime](double zp, const std::vector<double>&, std::vector<double>& g) {
            g[0] = bagnold_shape(zp, h_prime);
            g[1] = 1.0;
          }};
  const double v_max = *std::max_element(y.begin(), y.end()), v_min = *std::min_element(y.begin(), y.end());
  const double scale = std::max({1.0, std::abs(v_max), std::abs(v_min)});
  const FitResult r = least_squares(m, x, y, {}, {0.0, y.front()}, {-100 * scale, -100 * scale},
                                    {100 * scale, 100 * scale}, false);
  return {r.parameters[0], r.errors[0], r.parameters[1], r.errors[1], h_prime, r.r2, r.rms, static_cast<int>(x.size())};
}

}  // namespace flatchute::analysis
