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

//! The (y, z) maps of ν, v and T.
void add_maps(const MomentSums& m, FlowProfiles& p) {
  for (std::size_t cell = 0; cell < m.grid.size(); ++cell) {
    p.map_nu.push_back(m.packing_fraction(cell));
    p.map_vx.push_back(m.velocity(cell, 0));
    p.map_vy.push_back(m.velocity(cell, 1));
    p.map_vz.push_back(m.velocity(cell, 2));
    p.map_temperature.push_back(m.temperature(cell));
  }
}

//! ν(z), v_x(z) (all across and in the central part) and T(z): sums over y of the moments, so the
//! averages are mass-weighted over the width. Returns the grains' volume per z bin, all snapshots.
std::vector<double> add_z_profiles(const MomentSums& m, const Config& c, const AnalysisOptions& o, FlowProfiles& p) {
  const GridYZ& grid = m.grid;
  const double y_lo = 0.5 * c.width * (1 - o.centre_fraction), y_hi = 0.5 * c.width * (1 + o.centre_fraction);
  std::vector<double> volume_z(grid.nz, 0.0);
  for (int k = 0; k < grid.nz; ++k) {
    double vol = 0, mom = 0, vol_c = 0, mom_c = 0, t_sum = 0, t_vol = 0;
    for (int j = 0; j < grid.ny; ++j) {
      const auto cell = grid.index(j, k);
      vol += m.volume[cell], mom += m.momentum[0][cell];
      if (grid.y_centre(j) > y_lo && grid.y_centre(j) < y_hi) vol_c += m.volume[cell], mom_c += m.momentum[0][cell];
      if (m.volume[cell] > 0) t_sum += m.volume[cell] * m.temperature(cell), t_vol += m.volume[cell];
    }
    volume_z[k] = vol;
    p.nu_z.push_back(m.snapshots > 0 ? vol / (m.snapshots * c.length * c.width * grid.dz) : nan);
    p.vx_z.push_back(vol > 0 ? mom / vol : nan);
    p.vx_z_centre.push_back(vol_c > 0 ? mom_c / vol_c : nan);
    // Paper: T(z) is computed in the bulk, above z0 (the shear at the basal layer would pollute it).
    p.temperature_z.push_back(grid.z_centre(k) > o.z0 && t_vol > 0 ? t_sum / t_vol : nan);
  }
  p.nu_z_smooth = smooth(p.nu_z, grid.dz, 0.5);
  return volume_z;
}

//! What the side walls give: μ̂_W over the whole height, and their vertical support of the grains.
struct SideWalls {
  double friction = nan;
  std::vector<double> support_z;  //!< F^{w→g}_z per wall bin, both walls (mg)
};

//! μ_W(z) = |f_t| / |f_n| and the walls' stresses, the two walls together (tangential parts add,
//! normals by magnitude).
SideWalls add_side_walls(const WindowSums& sums, const Config& c, FlowProfiles& p) {
  SideWalls w;
  if (sums.wall_steps == 0) return w;
  const bool walls = c.side_walls;
  const std::size_t bins = sums.wall_bins(left_wall);
  const double b = sums.wall_bin_width;
  auto normal = [&](std::size_t k) {
    return std::abs(sums.wall_mean(true, left_wall, k, 1)) + std::abs(sums.wall_mean(true, right_wall, k, 1));
  };
  double fn_max = 0;
  for (std::size_t k = 0; k < bins; ++k) fn_max = std::max(fn_max, normal(k));
  double Ft[3] = {0, 0, 0}, Fn = 0;
  for (std::size_t k = 0; k < bins; ++k) {
    const double fn = normal(k);
    double ft[3];
    for (int a = 0; a < 3; ++a) ft[a] = sums.wall_mean(false, left_wall, k, a) + sums.wall_mean(false, right_wall, k, a);
    for (int a = 0; a < 3; ++a) Ft[a] += ft[a];
    Fn += fn;
    const double ftn = std::sqrt(ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]);
    p.wall_z.push_back((k + 0.5) * b);
    p.wall_friction.push_back(walls && fn > 1e-3 * fn_max ? ftn / fn : nan);
    p.wall_normal_stress.push_back(0.5 * fn / (c.length * b));  // mean over the two walls (mg/D²)
    p.wall_tangential_stress.push_back(0.5 * ftn / (c.length * b));
    w.support_z.push_back(-ft[2]);
  }
  if (walls && Fn > 0) w.friction = std::sqrt(Ft[0] * Ft[0] + Ft[1] * Ft[1] + Ft[2] * Ft[2]) / Fn;
  return w;
}

//! P(z): Paper, "Pressure and effective friction": the weight of the grains above z (times cos θ)
//! minus the side walls' vertical tangential force on them, per unit base area; and P normalised by
//! the base's. Returns P at the base (mg/D²).
double add_pressure(const MomentSums& m, const std::vector<double>& volume_z, const SideWalls& w, double wall_bin,
                    const Config& c, FlowProfiles& p) {
  const GridYZ& grid = m.grid;
  const double cos_theta = std::cos(c.angle_deg * std::numbers::pi / 180), area = c.length * c.width;
  std::vector<double> volume_per_snapshot(grid.nz);
  for (int k = 0; k < grid.nz; ++k) volume_per_snapshot[k] = m.snapshots > 0 ? volume_z[k] / m.snapshots : 0.0;
  auto pressure_at = [&](double z) {
    const double weight = grain_density * c.gravity * cos_theta * above(volume_per_snapshot, grid.dz, z);
    return (weight - (w.support_z.empty() ? 0.0 : above(w.support_z, wall_bin, z))) / area;
  };
  for (int k = 0; k < grid.nz; ++k) p.pressure.push_back(pressure_at(grid.z_centre(k)));
  const double p_base = pressure_at(0.0);
  for (double v : p.pressure) p.pressure_normalised.push_back(p_base > 0 ? v * c.mass_holdup / p_base : nan);
  return p_base;
}

//! H_p: P ≈ (H_p − z) ν̄ ρ g cos θ over the bulk, from z0 to where P has fallen to a fraction of P(z0).
struct Hydrostatic {
  double height = nan, packing_fraction = nan, bulk_packing_fraction = nan;
};

Hydrostatic fit_hydrostatic(const FlowProfiles& p, const AnalysisOptions& o) {
  const double p_z0 = interpolate(p.z, p.pressure_normalised, o.z0);
  std::vector<double> fz, fp, fnu;
  for (std::size_t k = 0; k < p.z.size(); ++k)
    if (p.z[k] >= o.z0 && p.pressure_normalised[k] >= o.hydrostatic_floor * p_z0)
      fz.push_back(p.z[k]), fp.push_back(p.pressure_normalised[k]), fnu.push_back(p.nu_z[k]);
    else if (p.z[k] >= o.z0)
      break;
  Hydrostatic h;
  if (fz.size() < 3) return h;
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(fz.data(), 1, fp.data(), 1, fz.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  h.height = -c0 / c1;
  h.packing_fraction = -c1;
  double s = 0;
  for (double v : fnu) s += v;
  h.bulk_packing_fraction = s / fnu.size();
  return h;
}

//! H_v: the height of the maximum of v_x(z) in the central part, within the flow.
double velocity_max_height(const FlowProfiles& p, const AnalysisOptions& o) {
  double h_v = nan, vmax = -1e300;
  for (std::size_t k = 1; k + 1 < p.z.size(); ++k)
    if (p.nu_z[k] > o.dense && std::isfinite(p.vx_z_centre[k]) && p.vx_z_centre[k] > vmax) vmax = p.vx_z_centre[k], h_v = p.z[k];
  return h_v;
}

//! The five gradients of the x-averaged field at (j, k), averaged over the dense cells of row k:
//! false when row k has none.
bool mean_gradients(const Grid2& g2, const GridYZ& grid, int k, double dense, double out[5]) {
  int count = 0;
  for (int a = 0; a < 5; ++a) out[a] = 0;
  for (int j = 0; j < grid.ny; ++j) {
    if (!g2.dense(j, k, dense)) continue;
    const double d[5] = {derivative(g2, j, k, 0, 0, grid.dy, dense), derivative(g2, j, k, 0, 1, grid.dz, dense),
                         derivative(g2, j, k, 1, 0, grid.dy, dense), derivative(g2, j, k, 2, 1, grid.dz, dense),
                         derivative(g2, j, k, 2, 0, grid.dy, dense) + derivative(g2, j, k, 1, 1, grid.dz, dense)};
    if (!std::all_of(d, d + 5, [](double x) { return std::isfinite(x); })) continue;
    for (int a = 0; a < 5; ++a) out[a] += d[a];
    ++count;
  }
  if (count == 0) return false;
  for (int a = 0; a < 5; ++a) out[a] /= count;
  return true;
}

//! |⟨γ̇⟩|(z), its deviator's norm and I(z): gradients of the x-averaged field, then the tensor
//! averaged over y at each z. Returns the largest relative difference of the two norms in the bulk.
double add_strain_rate(const MomentSums& m, const AnalysisOptions& o, FlowProfiles& p) {
  const GridYZ& grid = m.grid;
  const Grid2 g2{m, grid.ny, grid.nz};
  double worst_deviator = 0;
  for (int k = 0; k < grid.nz; ++k) {
    double g[5];
    if (!mean_gradients(g2, grid, k, o.dense, g)) {
      p.strain_rate.push_back(nan), p.strain_rate_deviator.push_back(nan), p.inertial_number.push_back(nan);
      continue;
    }
    const double norm = strain_rate_norm(g[0], g[1], g[2], g[3], g[4], false);
    const double dev = strain_rate_norm(g[0], g[1], g[2], g[3], g[4], true);
    p.strain_rate.push_back(norm);
    p.strain_rate_deviator.push_back(dev);
    // Paper: I(z) = |⟨γ̇⟩(z)| D / sqrt(P(z)/ρ_g), with the grain density ρ_g.
    p.inertial_number.push_back(p.pressure[k] > 0 ? norm / std::sqrt(p.pressure[k] / grain_density) : nan);
    if (p.z[k] > o.z0 && p.z[k] < o.i_top && norm > 0) worst_deviator = std::max(worst_deviator, (norm - dev) / norm);
  }
  return worst_deviator;
}

//! ⟨I⟩: the mean of I(z) over the bulk, z0 < z < i_top.
double mean_inertial_number(const FlowProfiles& p, const AnalysisOptions& o) {
  double i_sum = 0;
  int i_count = 0;
  for (std::size_t k = 0; k < p.z.size(); ++k)
    if (p.z[k] > o.z0 && p.z[k] < o.i_top && std::isfinite(p.inertial_number[k])) i_sum += p.inertial_number[k], ++i_count;
  return i_count ? i_sum / i_count : nan;
}

//! v_x(y) averaged over z (mass-weighted) and T(y) of the basal layer, smoothed over ±2.5 D. Returns
//! the basal layer's mean temperature.
double add_y_profiles(const WindowSums& sums, FlowProfiles& p) {
  const MomentSums &m = sums.all, &b = sums.basal;
  const GridYZ& grid = m.grid;
  std::vector<double> vx_y, t_base;
  double t_base_sum = 0, t_base_vol = 0;
  for (int j = 0; j < grid.ny; ++j) {
    double vol = 0, mom = 0, bv = 0, bm[3] = {0, 0, 0}, bs = 0;
    for (int k = 0; k < grid.nz; ++k) {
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
  return t_base_vol > 0 ? t_base_sum / t_base_vol : nan;
}

//! Paper, Fig. "Pbase": the base's pressure across the channel, smoothed over ±1D, normalised so
//! that its mean is the mass holdup.
void add_base_pressure(const WindowSums& sums, const Config& c, FlowProfiles& p) {
  if (sums.wall_steps == 0) return;
  const std::size_t bins = sums.wall_bins(base_wall);
  std::vector<double> f;
  for (std::size_t k = 0; k < bins; ++k) {
    f.push_back(-sums.wall_mean(true, base_wall, k, 2));  // the grains push the base down
    p.base_y.push_back((k + 0.5) * sums.wall_bin_width);
  }
  const std::vector<double> smoothed = smooth(f, sums.wall_bin_width, 1.0, sums.all.grid.periodic_y);
  double mean = 0;
  for (double v : smoothed) mean += v / bins;
  for (double v : smoothed) p.base_pressure.push_back(mean > 0 ? v * c.mass_holdup / mean : nan);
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
  FlowProfiles p;
  for (int k = 0; k < m.grid.nz; ++k) p.z.push_back(m.grid.z_centre(k));
  for (int j = 0; j < m.grid.ny; ++j) p.y.push_back(m.grid.y_centre(j));
  add_maps(m, p);
  const std::vector<double> volume_z = add_z_profiles(m, c, o, p);
  const SideWalls walls = add_side_walls(sums, c, p);
  const double p_base = add_pressure(m, volume_z, walls, sums.wall_bin_width, c, p);
  const Hydrostatic h = fit_hydrostatic(p, o);
  const double worst_deviator = add_strain_rate(m, o, p);
  const double basal_temperature = add_y_profiles(sums, p);
  add_base_pressure(sums, c, p);

  const double tan_theta = std::tan(c.angle_deg * std::numbers::pi / 180);
  auto& s = p.scalars;
  s["sliding_velocity"] = interpolate(p.z, p.vx_z, o.z0);
  s["hydrostatic_height"] = h.height;
  s["velocity_max_height"] = velocity_max_height(p, o);
  s["bulk_packing_fraction"] = h.bulk_packing_fraction;
  s["hydrostatic_packing_fraction"] = h.packing_fraction;
  s["wall_friction"] = walls.friction;
  s["wall_friction_ratio"] = walls.friction * h.height / c.width;
  s["mean_inertial_number"] = mean_inertial_number(p, o);
  s["effective_friction"] = c.side_walls && sums.wall_steps > 0 ? tan_theta - walls.friction * (h.height - o.z0) / c.width
                                                                 : tan_theta;
  s["basal_temperature"] = basal_temperature;
  s["deviator_relative_difference"] = worst_deviator;
  s["base_pressure_raw"] = p_base;
  return p;
}

}  // namespace flatchute::analysis
