#include "average/steady_state.hpp"

#include <cmath>

namespace flatchute {

EnergyTrend energy_trend(const double* t, const double* ke, std::size_t count) {
  EnergyTrend e;
  const double n = static_cast<double>(count);
  double t_mean = 0;
  for (std::size_t k = 0; k < count; ++k) t_mean += t[k], e.mean += ke[k];
  t_mean /= n, e.mean /= n;
  // Centred sums, as GSL's gsl_fit_linear computes them.
  double stt = 0, ste = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double dt = t[k] - t_mean;
    stt += dt * dt, ste += dt * (ke[k] - e.mean);
  }
  e.slope = stt > 0 ? ste / stt : 0;
  e.intercept = e.mean - e.slope * t_mean;
  double sum2 = 0;
  for (std::size_t k = 0; k < count; ++k) sum2 += std::pow(ke[k] - (e.intercept + e.slope * t[k]), 2);
  e.rms = std::sqrt(sum2 / n);
  e.drift = std::abs(e.slope) * (t[count - 1] - t[0]);
  return e;
}

bool steady_stretch(const double* t, const double* ke, std::size_t count) {
  if (count < 6) return false;
  const std::size_t half = count / 2;
  const EnergyTrend whole = energy_trend(t, ke, count), first = energy_trend(t, ke, half),
                    second = energy_trend(t + half, ke + half, count - half);
  auto level = [&](const EnergyTrend& half) { return half.drift < 2 * half.rms || half.drift < 0.1 * whole.mean; };
  return whole.steady() && level(first) && level(second) && std::abs(second.mean - first.mean) < 0.1 * whole.mean;
}

bool at_rest(const double* t, const double* ke, const double* x, std::size_t count, double interval) {
  constexpr double eps = 1e-9;  // time comparisons of whole numbers of steps
  if (count == 0) return false;
  const double now = t[count - 1], from = now - interval;
  if (t[0] > from + eps) return false;  // not long enough yet
  std::size_t first = 0;
  while (t[first] < from - eps) ++first;
  for (std::size_t k = first; k < count; ++k)
    if (!(ke[k] < rest_kinetic_energy)) return false;
  return x[count - 1] - x[first] < rest_drift;
}

}  // namespace flatchute
