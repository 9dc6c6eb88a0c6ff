#include "profiles/flow_profiles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gsl/gsl_fit.h>

#include "core/channel.hpp"
#include "core/walls.hpp"
#include "profiles/smoothing.hpp"

namespace flatchute::analysis {
namespace {

constexpr double grain_density = 6.0 / std::numbers::pi;  // ρ_g: a grain of diameter D has mass m (m/D³)
const double nan = std::nan("");

//! Sum of per-bin values above height h on bins [k b, (k+1) b), the bin containing h counted pro rata.
double above(const std::vector<double>& per_bin, double bin, double h) {
  double total = 0;
  for (std::size_t k = 0; k < per_bin.size(); ++k) {
    const double lo = k * bin, hi = lo + bin;
    if (lo >= h) total += per_bin[k];
    else if (hi > h) total += per_bin[k] * (hi - h) / bin;
  }
  return total;
}

struct Grid2 {
  const MomentSums& m;
  int ny, nz;
  double v(int j, int k, int a) const { return m.velocity(m.grid.index(j, k), a); }
  bool dense(int j, int k, double floor) const {
    return j >= 0 && j < ny && k >= 0 && k < nz && m.packing_fraction(m.grid.index(j, k)) > floor;
  }
};

//! Centred difference of component a along y (axis 0) or z (axis 1), one-sided at the flow's edges.
double derivative(const Grid2& g, int j, int k, int a, int axis, double step, double floor) {
  const int dj = axis == 0, dk = axis == 1;
  const bool lo = g.dense(j - dj, k - dk, floor), hi = g.dense(j + dj, k + dk, floor);
  if (lo && hi) return (g.v(j + dj, k + dk, a) - g.v(j - dj, k - dk, a)) / (2 * step);
  if (hi) return (g.v(j + dj, k + dk, a) - g.v(j, k, a)) / step;
  if (lo) return (g.v(j, k, a) - g.v(j - dj, k - dk, a)) / step;
  return nan;
}

}  // namespace

double strain_rate_norm(double dy_vx, double dz_vx, double dy_vy, double dz_vz, double yz, bool deviator) {
  // γ̇_xy = ∂_y v_x, γ̇_xz = ∂_z v_x, γ̇_yy = 2 ∂_y v_y, γ̇_zz = 2 ∂_z v_z, γ̇_yz = ∂_y v_z + ∂_z v_y
  const double yy = 2 * dy_vy, zz = 2 * dz_vz;
  double sum = 2 * dy_vx * dy_vx + 2 * dz_vx * dz_vx + yy * yy + zz * zz + 2 * yz * yz;
  if (deviator) sum -= (yy + zz) * (yy + zz) / 3;
  return std::sqrt(0.5 * std::max(sum, 0.0));
}

FlowProfiles derive_profiles(const WindowSums& sums, const Config& c, const AnalysisOptions& o) {
  const MomentSums& m = sums.all;
  const GridYZ& grid = m.grid;
  const int ny = grid.ny, nz = grid.nz;
  const double L = c.length, W = c.width;
  const double cos_theta = std::cos(c.angle_deg * std::numbers::pi / 180), tan_theta = std::tan(c.angle_deg * std::numbers::pi / 180);
  FlowProfiles p;
  for (int k = 0; k < nz; ++k) p.z.push_back(grid.z_centre(k));
  for (int j = 0; j < ny; ++j) p.y.push_back(grid.y_centre(j));

  // Maps.
  for (std::size_t cell = 0; cell < grid.size(); ++cell) {
    p.map_nu.push_back(m.packing_fraction(cell));
    p.map_vx.push_back(m.velocity(cell, 0));
    p.map_vy.push_back(m.velocity(cell, 1));
    p.map_vz.push_back(m.velocity(cell, 2));
    p.map_temperature.push_back(m.temperature(cell));
  }

  // z profiles: sums over y of the moments, so the averages are mass-weighted over the width.
  const double y_lo = 0.5 * W * (1 - o.centre_fraction), y_hi = 0.5 * W * (1 + o.centre_fraction);
  std::vector<double> volume_z(nz, 0.0);
  for (int k = 0; k < nz; ++k) {
    double vol = 0, mom = 0, vol_c = 0, mom_c = 0, t_sum = 0, t_vol = 0;
    for (int j = 0; j < ny; ++j) {
      const auto cell = grid.index(j, k);
      vol += m.volume[cell], mom += m.momentum[0][cell];
      if (grid.y_centre(j) > y_lo && grid.y_centre(j) < y_hi) vol_c += m.volume[cell], mom_c += m.momentum[0][cell];
      if (m.volume[cell] > 0) t_sum += m.volume[cell] * m.temperature(cell), t_vol += m.volume[cell];
    }
    volume_z[k] = vol;
    p.nu_z.push_back(m.snapshots > 0 ? vol / (m.snapshots * L * W * grid.dz) : nan);
    p.vx_z.push_back(vol > 0 ? mom / vol : nan);
    p.vx_z_centre.push_back(vol_c > 0 ? mom_c / vol_c : nan);
    // Paper: T(z) is computed in the bulk, above z0 (the shear at the basal layer would pollute it).
    p.temperature_z.push_back(grid.z_centre(k) > o.z0 && t_vol > 0 ? t_sum / t_vol : nan);
  }
  p.nu_z_smooth = smooth(p.nu_z, grid.dz, 0.5);

  // Side walls: μ_W(z) = |f_t| / |f_n|, the two walls together (tangential parts add, normals by magnitude).
  const bool walls = c.side_walls && sums.wall_steps > 0;
  double Ft[3] = {0, 0, 0}, Fn = 0;
  std::vector<double> wall_support_z;  // F^{w→g}_z per bin, both walls (mg)
  if (sums.wall_steps > 0) {
    const std::size_t bins = sums.wall_bins(left_wall);
    const double b = sums.wall_bin_width, fn_max = [&] {
      double mx = 0;
      for (std::size_t k = 0; k < bins; ++k)
        mx = std::max(mx, std::abs(sums.wall_mean(true, left_wall, k, 1)) + std::abs(sums.wall_mean(true, right_wall, k, 1)));
      return mx;
    }();
    for (std::size_t k = 0; k < bins; ++k) {
      const double fn = std::abs(sums.wall_mean(true, left_wall, k, 1)) + std::abs(sums.wall_mean(true, right_wall, k, 1));
      double ft[3];
      for (int a = 0; a < 3; ++a) ft[a] = sums.wall_mean(false, left_wall, k, a) + sums.wall_mean(false, right_wall, k, a);
      for (int a = 0; a < 3; ++a) Ft[a] += ft[a];
      Fn += fn;
      const double ftn = std::sqrt(ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]);
      p.wall_z.push_back((k + 0.5) * b);
      p.wall_friction.push_back(walls && fn > 1e-3 * fn_max ? ftn / fn : nan);
      p.wall_normal_stress.push_back(0.5 * fn / (L * b));  // mean over the two walls (mg/D²)
      p.wall_tangential_stress.push_back(0.5 * ftn / (L * b));
      wall_support_z.push_back(-ft[2]);
    }
  }
  const double mu_wall = walls && Fn > 0 ? std::sqrt(Ft[0] * Ft[0] + Ft[1] * Ft[1] + Ft[2] * Ft[2]) / Fn : nan;

  // P(z): Paper, "Pressure and effective friction": the weight of the grains above z (times cos θ)
  // minus the side walls' vertical tangential force on them, per unit base area.
  std::vector<double> volume_per_snapshot(nz);
  for (int k = 0; k < nz; ++k) volume_per_snapshot[k] = m.snapshots > 0 ? volume_z[k] / m.snapshots : 0.0;
  for (int k = 0; k < nz; ++k) {
    const double z = grid.z_centre(k);
    const double weight = grain_density * c.gravity * cos_theta * above(volume_per_snapshot, grid.dz, z);
    const double support = wall_support_z.empty() ? 0.0 : above(wall_support_z, sums.wall_bin_width, z);
    p.pressure.push_back((weight - support) / (L * W));
  }
  const double base_weight = grain_density * c.gravity * cos_theta * above(volume_per_snapshot, grid.dz, 0.0);
  const double p_base = (base_weight - (wall_support_z.empty() ? 0.0 : above(wall_support_z, sums.wall_bin_width, 0.0))) / (L * W);
  for (double v : p.pressure) p.pressure_normalised.push_back(p_base > 0 ? v * c.mass_holdup / p_base : nan);

  // H_p: P ≈ (H_p − z) ν̄ ρ g cos θ over the bulk, from z0 to where P has fallen to a fraction of P(z0).
  const double p_z0 = interpolate(p.z, p.pressure_normalised, o.z0);
  std::vector<double> fz, fp, fnu;
  for (int k = 0; k < nz; ++k)
    if (p.z[k] >= o.z0 && p.pressure_normalised[k] >= o.hydrostatic_floor * p_z0)
      fz.push_back(p.z[k]), fp.push_back(p.pressure_normalised[k]), fnu.push_back(p.nu_z[k]);
    else if (p.z[k] >= o.z0)
      break;
  double h_p = nan, nu_fit = nan, nu_bulk = nan;
  if (fz.size() >= 3) {
    double c0, c1, cov00, cov01, cov11, sumsq;
    gsl_fit_linear(fz.data(), 1, fp.data(), 1, fz.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    h_p = -c0 / c1;
    nu_fit = -c1;
    double s = 0;
    for (double v : fnu) s += v;
    nu_bulk = s / fnu.size();
  }

  // H_v: the height of the maximum of v_x(z) in the central part, within the flow.
  double h_v = nan, vmax = -1e300;
  for (int k = 1; k + 1 < nz; ++k)
    if (p.nu_z[k] > o.dense && std::isfinite(p.vx_z_centre[k]) && p.vx_z_centre[k] > vmax) vmax = p.vx_z_centre[k], h_v = p.z[k];

  // Strain rate: gradients of the x-averaged field, then the tensor averaged over y at each z.
  const Grid2 g2{m, ny, nz};
  double worst_deviator = 0;
  for (int k = 0; k < nz; ++k) {
    double sums5[5] = {0, 0, 0, 0, 0};
    int count = 0;
    for (int j = 0; j < ny; ++j) {
      if (!g2.dense(j, k, o.dense)) continue;
      const double d[5] = {derivative(g2, j, k, 0, 0, grid.dy, o.dense), derivative(g2, j, k, 0, 1, grid.dz, o.dense),
                           derivative(g2, j, k, 1, 0, grid.dy, o.dense), derivative(g2, j, k, 2, 1, grid.dz, o.dense),
                           derivative(g2, j, k, 2, 0, grid.dy, o.dense) + derivative(g2, j, k, 1, 1, grid.dz, o.dense)};
      if (!std::all_of(d, d + 5, [](double x) { return std::isfinite(x); })) continue;
      for (int a = 0; a < 5; ++a) sums5[a] += d[a];
      ++count;
    }
    if (count == 0) {
      p.strain_rate.push_back(nan), p.strain_rate_deviator.push_back(nan), p.inertial_number.push_back(nan);
      continue;
    }
    for (double& s : sums5) s /= count;
    const double norm = strain_rate_norm(sums5[0], sums5[1], sums5[2], sums5[3], sums5[4], false);
    const double dev = strain_rate_norm(sums5[0], sums5[1], sums5[2], sums5[3], sums5[4], true);
    p.strain_rate.push_back(norm);
    p.strain_rate_deviator.push_back(dev);
    // Paper: I(z) = |⟨γ̇⟩(z)| D / sqrt(P(z)/ρ_g), with the grain density ρ_g.
    p.inertial_number.push_back(p.pressure[k] > 0 ? norm / std::sqrt(p.pressure[k] / grain_density) : nan);
    if (p.z[k] > o.z0 && p.z[k] < o.i_top && norm > 0) worst_deviator = std::max(worst_deviator, (norm - dev) / norm);
  }
  double i_sum = 0;
  int i_count = 0;
  for (int k = 0; k < nz; ++k)
    if (p.z[k] > o.z0 && p.z[k] < o.i_top && std::isfinite(p.inertial_number[k])) i_sum += p.inertial_number[k], ++i_count;
  const double i_mean = i_count ? i_sum / i_count : nan;

  // y profiles: v_x averaged over z (mass-weighted), T of the basal layer, base pressure.
  const MomentSums& b = sums.basal;
  std::vector<double> vx_y, t_base;
  double t_base_sum = 0, t_base_vol = 0;
  for (int j = 0; j < ny; ++j) {
    double vol = 0, mom = 0, bv = 0, bm[3] = {0, 0, 0}, bs = 0;
    for (int k = 0; k < nz; ++k) {
      const auto cell = grid.index(j, k);
      vol += m.volume[cell], mom += m.momentum[0][cell];
      bv += b.volume[cell], bs += b.speed2[cell];
      for (int a = 0; a < 3; ++a) bm[a] += b.momentum[a][cell];
    }
    vx_y.push_back(vol > 0 ? mom / vol : nan);
    const double t = bv > 0 ? 0.5 * (bs / bv - (bm[0] * bm[0] + bm[1] * bm[1] + bm[2] * bm[2]) / (bv * bv)) : nan;
    t_base.push_back(t);
    if (bv > 0) t_base_sum += bv * t, t_base_vol += bv;
  }
  p.vx_y = smooth(vx_y, grid.dy, 2.5, grid.periodic_y);
  p.temperature_base_y = smooth(t_base, grid.dy, 2.5, grid.periodic_y);
  if (sums.wall_steps > 0) {
    const std::size_t bins = sums.wall_bins(base_wall);
    std::vector<double> f;
    for (std::size_t k = 0; k < bins; ++k) {
      f.push_back(-sums.wall_mean(true, base_wall, k, 2));  // the grains push the base down
      p.base_y.push_back((k + 0.5) * sums.wall_bin_width);
    }
    // Paper, Fig. "Pbase": smoothed over ±1D, normalised so that its mean is the mass holdup.
    const std::vector<double> smoothed = smooth(f, sums.wall_bin_width, 1.0, grid.periodic_y);
    double mean = 0;
    for (double v : smoothed) mean += v / bins;
    for (double v : smoothed) p.base_pressure.push_back(mean > 0 ? v * c.mass_holdup / mean : nan);
  }

  auto& s = p.scalars;
  s["sliding_velocity"] = interpolate(p.z, p.vx_z, o.z0);
  s["hydrostatic_height"] = h_p;
  s["velocity_max_height"] = h_v;
  s["bulk_packing_fraction"] = nu_bulk;
  s["hydrostatic_packing_fraction"] = nu_fit;
  s["wall_friction"] = mu_wall;
  s["wall_friction_ratio"] = mu_wall * h_p / W;
  s["mean_inertial_number"] = i_mean;
  s["effective_friction"] = walls ? tan_theta - mu_wall * (h_p - o.z0) / W : tan_theta;
  s["basal_temperature"] = t_base_vol > 0 ? t_base_sum / t_base_vol : nan;
  s["deviator_relative_difference"] = worst_deviator;
  s["base_pressure_raw"] = p_base;
  return p;
}

}  // namespace flatchute::analysis
