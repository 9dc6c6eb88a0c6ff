#include "profiles/regime.hpp"

#include <cmath>
#include <complex>

#include <gsl/gsl_cdf.h>

#include "profiles/smoothing.hpp"

namespace flatchute::analysis {
namespace {

//! Top of the bulk: 1 D below the flow's height H_p (NaN when H_p could not be fitted).
double bulk_top(const FlowProfiles& p) { return p.scalars.at("hydrostatic_height") - 1.0; }

//! Bulk cells of the (y, z) maps: above the rolling layer, below bulk_top, dense, with a velocity.
std::vector<std::size_t> bulk_cells(const FlowProfiles& p, const AnalysisOptions& o) {
  std::vector<std::size_t> cells;
  const double top = bulk_top(p);
  if (!std::isfinite(top)) return cells;
  const std::size_t ny = p.y.size();
  for (std::size_t k = 0; k < p.z.size(); ++k)
    for (std::size_t j = 0; j < ny; ++j) {
      const std::size_t c = k * ny + j;
      if (p.z[k] > o.z0 && p.z[k] < top && p.map_nu[c] > 0.1 && std::isfinite(p.map_vy[c])) cells.push_back(c);
    }
  return cells;
}

//! One pair of rolls across the width W and the bulk's depth, up along the walls and down in the
//! centre: (u_y, u_z) = (∂ψ/∂z, −∂ψ/∂y) of ψ = −sin(2π y/W) sin(π ζ), ζ the height within the bulk,
//! scaled to unit RMS speed over `cells`.
std::vector<std::array<double, 2>> roll_pair_mode(const FlowProfiles& p, const std::vector<std::size_t>& cells,
                                                  double width, double bottom, double top) {
  std::vector<std::array<double, 2>> u;
  double sum2 = 0;
  for (auto c : cells) {
    const double y = p.y[c % p.y.size()], zeta = (p.z[c / p.y.size()] - bottom) / (top - bottom);
    const double uy = -(M_PI / (top - bottom)) * std::sin(2 * M_PI * y / width) * std::cos(M_PI * zeta);
    const double uz = (2 * M_PI / width) * std::cos(2 * M_PI * y / width) * std::sin(M_PI * zeta);
    u.push_back({uy, uz});
    sum2 += uy * uy + uz * uz;
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(1, cells.size())));
  for (auto& v : u) v[0] /= rms, v[1] /= rms;
  return u;
}

//! Least-squares amplitude a of the map ≈ a u over the cells (NaN when no cell has a velocity).
double project(const FlowProfiles& p, const std::vector<std::size_t>& cells, const std::vector<std::array<double, 2>>& u) {
  double num = 0, den = 0;
  for (std::size_t q = 0; q < cells.size(); ++q) {
    const double vy = p.map_vy[cells[q]], vz = p.map_vz[cells[q]];
    if (!std::isfinite(vy) || !std::isfinite(vz)) continue;
    num += vy * u[q][0] + vz * u[q][1];
    den += u[q][0] * u[q][0] + u[q][1] * u[q][1];
  }
  return den > 0 ? num / den : std::nan("");
}

//! Fourier coefficient of wavenumber k across the (periodic) width of v̄_z averaged over the bulk's depth.
std::complex<double> transverse_mode(const FlowProfiles& p, const std::vector<std::size_t>& cells, int k, double width) {
  const std::size_t ny = p.y.size();
  std::vector<double> sum(ny, 0.0), count(ny, 0.0);
  for (auto c : cells)
    if (std::isfinite(p.map_vz[c])) sum[c % ny] += p.map_vz[c], count[c % ny] += 1;
  std::complex<double> coefficient = 0;
  for (std::size_t j = 0; j < ny; ++j)
    if (count[j] > 0) coefficient += (sum[j] / count[j]) * std::polar(1.0, -2 * M_PI * k * p.y[j] / width);
  return 2.0 * coefficient / static_cast<double>(ny);
}

//! Correlation of two blocks' transverse maps over the cells: Σ v_a·v_b / sqrt(Σ|v_a|² Σ|v_b|²).
double map_correlation(const FlowProfiles& a, const FlowProfiles& b, const std::vector<std::size_t>& cells) {
  double ab = 0, aa = 0, bb = 0;
  for (auto c : cells) {
    const double ay = a.map_vy[c], az = a.map_vz[c], by = b.map_vy[c], bz = b.map_vz[c];
    if (!(std::isfinite(ay) && std::isfinite(az) && std::isfinite(by) && std::isfinite(bz))) continue;
    ab += ay * by + az * bz, aa += ay * ay + az * az, bb += by * by + bz * bz;
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : std::nan("");
}

//! Each block's amplitude of the window's roll mode (side walls), or of its dominant transverse mode
//! (periodic y) projected on the phase of the other blocks' sum, so that noise averages to zero.
std::vector<double> block_amplitudes(RollMeasure& r, const FlowProfiles& all, const std::vector<FlowProfiles>& blocks,
                                     const std::vector<std::size_t>& cells, const Config& c, const AnalysisOptions& o) {
  std::vector<double> amplitudes;
  if (c.side_walls) {
    const auto u = roll_pair_mode(all, cells, c.width, o.z0, bulk_top(all));
    r.mode = 1, r.amplitude = project(all, cells, u);
    for (const auto& b : blocks) amplitudes.push_back(project(b, cells, u));
    return amplitudes;
  }
  const int k_max = std::max(1, static_cast<int>(all.y.size()) / 4);
  for (int k = 1; k <= k_max; ++k)
    if (const double a = std::abs(transverse_mode(all, cells, k, c.width)); a > r.amplitude) r.amplitude = a, r.mode = k;
  std::vector<std::complex<double>> coefficients;
  std::complex<double> total = 0;
  for (const auto& b : blocks) coefficients.push_back(transverse_mode(b, cells, r.mode, c.width)), total += coefficients.back();
  for (const auto& cb : coefficients) {
    const std::complex<double> others = total - cb;
    amplitudes.push_back(std::abs(others) > 0 ? std::real(cb * std::conj(others)) / std::abs(others) : std::nan(""));
  }
  return amplitudes;
}

//! Amplitude of ν(z) about its ±1 D running mean at `wavelength`, over bottom < z < top.
double layer_amplitude(const FlowProfiles& p, double bottom, double top, double wavelength) {
  const std::vector<double> trend = smooth(p.nu_z, p.z[1] - p.z[0], 1.0);
  std::complex<double> sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < p.z.size(); ++k)
    if (p.z[k] > bottom && p.z[k] < top && std::isfinite(trend[k]) && std::isfinite(p.nu_z[k]))
      sum += (p.nu_z[k] - trend[k]) * std::polar(1.0, -2 * M_PI * p.z[k] / wavelength), ++n;
  return n ? 2 * std::abs(sum) / n : std::nan("");
}

}  // namespace

RollMeasure measure_rolls(const FlowProfiles& all, const std::vector<FlowProfiles>& blocks, double window_length,
                          const Config& c, const AnalysisOptions& o, const RegimeCriteria& criteria) {
  RollMeasure r;
  const auto cells = bulk_cells(all, o);
  r.blocks = static_cast<int>(blocks.size());
  if (cells.empty() || blocks.size() < 3) return r;
  const std::vector<double> amplitudes = block_amplitudes(r, all, blocks, cells, c, o);
  r.error = standard_error(amplitudes);
  for (double a : amplitudes) r.blocks_same_sign += std::isfinite(a) && a * r.amplitude > 0;
  double correlation = 0;
  for (std::size_t b = 0; b + 1 < blocks.size(); ++b) correlation += map_correlation(blocks[b], blocks[b + 1], cells);
  r.persistence = correlation / static_cast<double>(blocks.size() - 1);
  r.threshold = gsl_cdf_tdist_Pinv(1 - 0.5 * (1 - criteria.confidence), static_cast<double>(blocks.size() - 1));
  r.present = std::abs(r.amplitude) > r.threshold * r.error && r.blocks_same_sign == r.blocks &&
              std::abs(r.amplitude) * window_length >= criteria.roll_transport;
  return r;
}

LayeringMeasure measure_layering(const FlowProfiles& all, const std::vector<FlowProfiles>& blocks,
                                 const RegimeCriteria& criteria) {
  LayeringMeasure l;
  const double bottom = criteria.layer_bottom, top = bulk_top(all);
  // Layers of spheres are 0.82 D (close-packed) to 1 D (square) apart: the peak is looked for in between, and
  // only over a window that holds one and a half of them.
  if (!std::isfinite(top) || top - bottom < 1.5 * 1.2) return l;
  for (double wavelength = 0.7; wavelength <= 1.2 + 1e-9; wavelength += 0.005)
    if (const double a = layer_amplitude(all, bottom, top, wavelength); a > l.amplitude)
      l.amplitude = a, l.wavelength = wavelength;
  std::vector<double> amplitudes;
  for (const auto& b : blocks) amplitudes.push_back(layer_amplitude(b, bottom, top, l.wavelength));
  l.error = standard_error(amplitudes);
  l.present = l.amplitude > criteria.layering;
  return l;
}

bool oscillates(const TimeWindow& w, const RegimeCriteria& criteria) {
  // A steady window (no net drift, halves alike) whose every block fluctuates about the window's
  // trend, the fluctuation crossing the trend back and forth: a slow transient, curved about a
  // straight line, crosses it about twice, and a flow decaying from one plateau to another is not steady.
  if (!w.steady) return false;
  bool every_block = !w.block_fluctuation.empty();
  for (double f : w.block_fluctuation) every_block &= f > 0.5 * criteria.oscillation_cv;
  return w.kinetic_energy_cv > criteria.oscillation_cv && every_block &&
         w.trend_crossings >= 2 * static_cast<int>(w.block_fluctuation.size());
}

Regime classify(const TimeWindow& window, const FlowProfiles& all, const std::vector<FlowProfiles>& blocks,
                const Config& c, const AnalysisOptions& o, const RegimeCriteria& criteria) {
  Regime r;
  r.rolls = measure_rolls(all, blocks, window.end - window.start, c, o, criteria);
  r.layers = measure_layering(all, blocks, criteria);
  r.oscillating = oscillates(window, criteria);
  if (window.kinetic_energy < criteria.stopped_energy) r.label = "stopped";
  else if (r.oscillating) r.label = "oscillating";
  else if (r.rolls.present) r.label = "convective";
  else if (r.layers.present) r.label = "unidirectional-layered";
  else r.label = "unidirectional";
  return r;
}

}  // namespace flatchute::analysis
