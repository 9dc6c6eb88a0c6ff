#include "integrate/velocity_verlet.hpp"

#include <algorithm>
#include <limits>

namespace flatchute {

namespace {

//! Fixed grains of a bumpy base never move, and collect only the grains' forces (for the base's
//! force profile): nothing predicted, nothing but contacts in their forces. Grains [begin, end).
void start_fixed_grains(Grains& g, PredictedVelocities& p, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    p.vx[i] = p.vy[i] = p.vz[i] = p.wx[i] = p.wy[i] = p.wz[i] = 0.0;
    g.fx[i] = g.fy[i] = g.fz[i] = g.tx[i] = g.ty[i] = g.tz[i] = 0.0;
  }
}

}  // namespace

// The passes take raw pointers to distinct arrays and are declared simd (in an outlined parallel
// region they would otherwise lose the restrict qualifiers): each grain's values stay in registers
// and the loop is vectorised. Vector lanes do the same IEEE operations as scalar code, so the bytes do not change.
void VelocityVerlet::close_step(Grains& g) const {
  const double h = 0.5 * dt;
  const long n = static_cast<long>(g.mobile_count);
  double *__restrict vx = g.vx.data(), *__restrict vy = g.vy.data(), *__restrict vz = g.vz.data();
  double *__restrict wx = g.wx.data(), *__restrict wy = g.wy.data(), *__restrict wz = g.wz.data();
  const double *__restrict fx = g.fx.data(), *__restrict fy = g.fy.data(), *__restrict fz = g.fz.data();
  const double *__restrict tx = g.tx.data(), *__restrict ty = g.ty.data(), *__restrict tz = g.tz.data();
  const double* __restrict diameter = g.diameter.data();
#pragma omp parallel for simd schedule(static)
  for (long i = 0; i < n; ++i) {
    const double a = h / grain_mass(diameter[i]), b = h / grain_inertia(diameter[i]);
    vx[i] += fx[i] * a, vy[i] += fy[i] * a, vz[i] += fz[i] * a;
    wx[i] += tx[i] * b, wy[i] += ty[i] * b, wz[i] += tz[i] * b;
  }
}

namespace {
// The pass of VelocityVerlet::advance, with the closing half kick compiled in or out (a branch inside
// the loop would keep it from vectorising).
template <bool close_last>
DisplacementRange advance_grains(Grains& g, const Channel& box, double dt, const Vec3& gravity, PredictedVelocities& p,
                                 const ReferencePositions& reference, IndexRange mobile) {
  const double h = 0.5 * dt, step = dt, length = box.length, width = box.width;
  const double gx = gravity.x(), gy = gravity.y(), gz = gravity.z();
  const bool periodic_y = box.periodic_y;
  const long begin = static_cast<long>(mobile.begin), end = static_cast<long>(mobile.end);
  double *__restrict x = g.x.data(), *__restrict y = g.y.data(), *__restrict z = g.z.data();
  double *__restrict vx = g.vx.data(), *__restrict vy = g.vy.data(), *__restrict vz = g.vz.data();
  double *__restrict wx = g.wx.data(), *__restrict wy = g.wy.data(), *__restrict wz = g.wz.data();
  double *__restrict fx = g.fx.data(), *__restrict fy = g.fy.data(), *__restrict fz = g.fz.data();
  double *__restrict tx = g.tx.data(), *__restrict ty = g.ty.data(), *__restrict tz = g.tz.data();
  double *__restrict pvx = p.vx.data(), *__restrict pvy = p.vy.data(), *__restrict pvz = p.vz.data();
  double *__restrict pwx = p.wx.data(), *__restrict pwy = p.wy.data(), *__restrict pwz = p.wz.data();
  std::int64_t *__restrict image_x = g.image_x.data(), *__restrict image_y = g.image_y.data();
  const double* __restrict diameter = g.diameter.data();
  const double *__restrict x0 = reference.x, *__restrict y0 = reference.y, *__restrict z0 = reference.z;
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest, across2 = 0;
#pragma omp simd reduction(min : lowest) reduction(max : highest, across2)
  for (long i = begin; i < end; ++i) {
    const double m = grain_mass(diameter[i]), a = h / m, b = h / grain_inertia(diameter[i]);
    const double f[3] = {fx[i], fy[i], fz[i]}, t[3] = {tx[i], ty[i], tz[i]};
    double v[3] = {vx[i], vy[i], vz[i]}, w[3] = {wx[i], wy[i], wz[i]};
    if constexpr (close_last)
      for (int k = 0; k < 3; ++k) v[k] += f[k] * a, w[k] += t[k] * b;
    for (int k = 0; k < 3; ++k) v[k] += f[k] * a, w[k] += t[k] * b;
    vx[i] = v[0], vy[i] = v[1], vz[i] = v[2], wx[i] = w[0], wy[i] = w[1], wz[i] = w[2];
    const double px = x[i] + v[0] * step, py = y[i] + v[1] * step, pz = z[i] + v[2] * step;
    z[i] = pz;
    // Selects, not branches, so that the loop vectorises.
    const bool over_x = px >= length, under_x = px < 0;
    const double x_over = px - length, x_under = px + length;
    const double new_x = over_x ? x_over : (under_x ? x_under : px);
    x[i] = new_x;
    // Stored only on a wrap (a masked store): the other cache lines of the counts stay clean.
    if (over_x | under_x) image_x[i] += static_cast<std::int64_t>(over_x) - static_cast<std::int64_t>(under_x);
    const bool over_y = periodic_y & (py >= width), under_y = periodic_y & (py < 0);
    const double y_over = py - width, y_under = py + width;
    const double new_y = over_y ? y_over : (under_y ? y_under : py);
    y[i] = new_y;
    if (over_y | under_y) image_y[i] += static_cast<std::int64_t>(over_y) - static_cast<std::int64_t>(under_y);
    const double dx = Channel::nearest(new_x - x0[i], length), dy_raw = new_y - y0[i], dz = pz - z0[i];
    const double dy = periodic_y ? Channel::nearest(dy_raw, width) : dy_raw;
    lowest = std::min(lowest, dx), highest = std::max(highest, dx);
    across2 = std::max(across2, dy * dy + dz * dz);
    pvx[i] = v[0] + f[0] * a, pvy[i] = v[1] + f[1] * a, pvz[i] = v[2] + f[2] * a;
    pwx[i] = w[0] + t[0] * b, pwy[i] = w[1] + t[1] * b, pwz[i] = w[2] + t[2] * b;
    fx[i] = m * gx, fy[i] = m * gy, fz[i] = m * gz;
    tx[i] = ty[i] = tz[i] = 0.0;
  }
  DisplacementRange moved{lowest, highest, across2};
  if (g.size() > g.mobile_count) moved.include_resting();
  return moved;
}
}  // namespace

DisplacementRange VelocityVerlet::advance(Grains& g, const Channel& box, bool close_last, PredictedVelocities& p,
                                          const ReferencePositions& reference, const GrainShare& share) const {
  const DisplacementRange moved = close_last ? advance_grains<true>(g, box, dt, gravity, p, reference, share.mobile)
                                             : advance_grains<false>(g, box, dt, gravity, p, reference, share.mobile);
  start_fixed_grains(g, p, share.fixed.begin, share.fixed.end);
  return moved;
}

void VelocityVerlet::start_first_evaluation(Grains& g, PredictedVelocities& p) const {
  p.resize(g.size());
  for (std::size_t i = 0; i < g.mobile_count; ++i) {
    p.vx[i] = g.vx[i], p.vy[i] = g.vy[i], p.vz[i] = g.vz[i], p.wx[i] = g.wx[i], p.wy[i] = g.wy[i], p.wz[i] = g.wz[i];
    const double m = grain_mass(g.diameter[i]);
    g.fx[i] = m * gravity.x(), g.fy[i] = m * gravity.y(), g.fz[i] = m * gravity.z();
    g.tx[i] = g.ty[i] = g.tz[i] = 0.0;
  }
  start_fixed_grains(g, p, g.mobile_count, g.size());
}

}  // namespace flatchute
