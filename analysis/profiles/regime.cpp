#include "profiles/regime.hpp"

#include <cmath>

#include "profiles/smoothing.hpp"

namespace flatchute::analysis {
namespace {

//! Bulk cells: above the rolling layer, below the hydrostatic surface less 1 D, dense enough.
std::vector<std::size_t> bulk_cells(const FlowProfiles& p, const AnalysisOptions& o) {
  const double top = std::isfinite(p.scalars.at("hydrostatic_height")) ? p.scalars.at("hydrostatic_height") - 1.0 : 0.0;
  std::vector<std::size_t> cells;
  const std::size_t ny = p.y.size();
  for (std::size_t k = 0; k < p.z.size(); ++k)
    for (std::size_t j = 0; j < ny; ++j) {
      const std::size_t c = k * ny + j;
      if (p.z[k] > o.z0 && p.z[k] < top && p.map_nu[c] > 0.1 && std::isfinite(p.map_vy[c])) cells.push_back(c);
    }
  return cells;
}

//! ω_x = ∂_y v_z − ∂_z v_y at an interior cell (NaN at the edges of the grid).
double vorticity(const FlowProfiles& p, std::size_t c) {
  const std::size_t ny = p.y.size(), nz = p.z.size(), j = c % ny, k = c / ny;
  if (j == 0 || j + 1 >= ny || k == 0 || k + 1 >= nz) return std::nan("");
  const double dy = p.y[1] - p.y[0], dz = p.z[1] - p.z[0];
  return (p.map_vz[c + 1] - p.map_vz[c - 1]) / (2 * dy) - (p.map_vy[c + ny] - p.map_vy[c - ny]) / (2 * dz);
}

double mean_vorticity(const FlowProfiles& p, const std::vector<std::size_t>& cells, bool left) {
  double sum = 0;
  int n = 0;
  const double half = 0.5 * (p.y.back() + p.y.front());
  for (auto c : cells) {
    if ((p.y[c % p.y.size()] < half) != left) continue;
    const double w = vorticity(p, c);
    if (std::isfinite(w)) sum += w, ++n;
  }
  return n ? sum / n : std::nan("");
}

}  // namespace

Regime classify(const TimeWindow& window, const FlowProfiles& all, const std::vector<FlowProfiles>& blocks,
                const Config& c, const AnalysisOptions& o, const RegimeCriteria& criteria) {
  Regime r;
  r.kinetic_energy = window.kinetic_energy;
  r.kinetic_energy_cv = window.kinetic_energy_cv;
  const auto cells = bulk_cells(all, o);

  // Transverse circulation and its noise, from the spread of the blocks' fields.
  double strength = 0, noise = 0;
  int noisy = 0;
  for (auto cell : cells) {
    strength += std::hypot(all.map_vy[cell], all.map_vz[cell]) / cells.size();
    std::vector<double> vy, vz;
    for (const auto& b : blocks) vy.push_back(b.map_vy[cell]), vz.push_back(b.map_vz[cell]);
    const double se = std::hypot(standard_error(vy), standard_error(vz));
    if (std::isfinite(se)) noise += se, ++noisy;
  }
  r.roll_strength = strength;
  r.roll_noise = noisy ? noise / noisy : std::nan("");
  r.vorticity_left = mean_vorticity(all, cells, true);
  r.vorticity_right = mean_vorticity(all, cells, false);
  std::vector<double> left, right;
  for (const auto& b : blocks) left.push_back(mean_vorticity(b, cells, true)), right.push_back(mean_vorticity(b, cells, false));
  const double se_l = standard_error(left), se_r = standard_error(right);
  r.counter_rotating = r.vorticity_left * r.vorticity_right < 0 && std::abs(r.vorticity_left) > 2 * se_l &&
                       std::abs(r.vorticity_right) > 2 * se_r;

  // Layering: ν(z) about its ±1D running mean, in the bulk.
  const std::vector<double> trend = smooth(all.nu_z, all.z[1] - all.z[0], 1.0);
  const double top = all.scalars.at("hydrostatic_height") - 1.0;
  double sum2 = 0;
  int n = 0;
  for (std::size_t k = 0; k < all.z.size(); ++k)
    if (all.z[k] > o.z0 && all.z[k] < top && std::isfinite(trend[k])) sum2 += std::pow(all.nu_z[k] - trend[k], 2), ++n;
  r.layering = n ? std::sqrt(2 * sum2 / n) : 0.0;

  const bool rolls = cells.size() > 0 && blocks.size() >= 3 && r.roll_strength > criteria.roll_ratio * r.roll_noise &&
                     (!c.side_walls || r.counter_rotating);
  if (r.kinetic_energy < criteria.stopped_energy) r.label = "stopped";
  else if (r.kinetic_energy_cv > criteria.oscillation_cv) r.label = "oscillating";
  else if (rolls) r.label = "convective";
  else if (r.layering > criteria.layering) r.label = "unidirectional-layered";
  else r.label = "unidirectional";
  return r;
}

}  // namespace flatchute::analysis
