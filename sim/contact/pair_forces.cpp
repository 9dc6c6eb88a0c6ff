#include "contact/pair_forces.hpp"

#include <cmath>

#include "contact/spring_dashpot.hpp"

namespace flatchute {

namespace {
//! Velocity of i's contact point relative to j's: v_i − v_j + (r_i ω_i + r_j ω_j) × n.
Vec3 contact_point_velocity(const std::vector<double>* v[6], std::size_t i, std::size_t j, double ri, double rj,
                            const Vec3& n) {
  const Vec3 vi((*v[0])[i], (*v[1])[i], (*v[2])[i]), vj((*v[0])[j], (*v[1])[j], (*v[2])[j]);
  const Vec3 w = ri * Vec3((*v[3])[i], (*v[4])[i], (*v[5])[i]) + rj * Vec3((*v[3])[j], (*v[4])[j], (*v[5])[j]);
  return vi - vj + w.cross(n);
}
}  // namespace

void PairForces::evaluate(const Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                          double step_dt, VerletList& list) {
  const std::vector<double>* half[6] = {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz};
  const std::vector<double>* full[6] = {&now.vx, &now.vy, &now.vz, &now.wx, &now.wy, &now.wz};
  const std::size_t pairs = list.pair_count();
  for (auto* a : {&fx, &fy, &fz, &cx, &cy, &cz}) a->resize(pairs);
  touching.resize(pairs);
  const long n = static_cast<long>(g.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < n; ++i) {
    const double ri = 0.5 * g.diameter[i];
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      const double rj = 0.5 * g.diameter[j];
      const Vec3 d(box.dx(g.x[j] - g.x[i]), box.dy(g.y[j] - g.y[i]), g.z[j] - g.z[i]);
      const double dist2 = d.squaredNorm(), reach = ri + rj;
      if (dist2 >= reach * reach) {
        fx[k] = fy[k] = fz[k] = cx[k] = cy[k] = cz[k] = 0.0;
        touching[k] = 0;
        list.spring_x[k] = list.spring_y[k] = list.spring_z[k] = 0.0;
        continue;
      }
      const double dist = std::sqrt(dist2);
      const Vec3 n = d / dist;
      // A fixed base grain has infinite mass: the effective mass is the mobile grain's.
      const double m_eff = j < g.mobile_count ? g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]) : g.mass[i];
      Vec3 spring(list.spring_x[k], list.spring_y[k], list.spring_z[k]);
      const ContactGeometry geo{n, reach - dist, contact_point_velocity(full, i, j, ri, rj, n),
                                contact_point_velocity(half, i, j, ri, rj, n) * step_dt};
      const ContactForce f = linear_spring_dashpot(coefficients(law, std::sqrt(m_eff)), geo, spring);
      list.spring_x[k] = spring.x(), list.spring_y[k] = spring.y(), list.spring_z[k] = spring.z();
      fx[k] = f.force_on_i.x(), fy[k] = f.force_on_i.y(), fz[k] = f.force_on_i.z();
      cx[k] = f.torque_per_radius.x(), cy[k] = f.torque_per_radius.y(), cz[k] = f.torque_per_radius.z();
      touching[k] = 1;
    }
  }
}

void PairForces::gather(const VerletList& list, Grains& g) const {
  const long n = static_cast<long>(g.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    double f[3] = {0, 0, 0}, c[3] = {0, 0, 0};
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      f[0] += fx[k], f[1] += fy[k], f[2] += fz[k];
      c[0] += cx[k], c[1] += cy[k], c[2] += cz[k];
    }
    for (std::uint32_t q = list.col_start[i]; q < list.col_start[i + 1]; ++q) {
      const std::uint32_t k = list.col_pair[q];
      f[0] -= fx[k], f[1] -= fy[k], f[2] -= fz[k];
      c[0] += cx[k], c[1] += cy[k], c[2] += cz[k];
    }
    const double r = 0.5 * g.diameter[i];
    g.fx[i] += f[0], g.fy[i] += f[1], g.fz[i] += f[2];
    g.tx[i] += r * c[0], g.ty[i] += r * c[1], g.tz[i] += r * c[2];
  }
}

std::size_t PairForces::contact_count() const {
  std::size_t count = 0;
  for (auto t : touching) count += t;
  return count;
}

}  // namespace flatchute
