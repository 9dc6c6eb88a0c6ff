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
  contribution.resize(list.pair_count());
  // The hot loop is the distance test of pairs that do not touch: plain scalars and pointers, so that
  // nothing is reloaded after the (rare) writes of a contact's history.
  const double *x = g.x.data(), *y = g.y.data(), *z = g.z.data(), *d = g.diameter.data();
  const std::uint32_t *row = list.row_start.data(), *partner = list.partner.data();
  const std::uint8_t* touching = list.touching.data();
  const Channel cell = box;
  const std::size_t mobile = g.mobile_count;
  const long n = static_cast<long>(g.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], zi = z[i], ri = 0.5 * d[i];
    const std::uint32_t end = row[i + 1];
    for (std::uint32_t k = row[i]; k < end; ++k) {
      const std::uint32_t j = partner[k];
      const double dx = cell.dx(x[j] - xi), dy = cell.dy(y[j] - yi), dz = z[j] - zi;
      const double dist2 = dx * dx + dy * dy + dz * dz, reach = ri + 0.5 * d[j];
      if (dist2 >= reach * reach) {
        if (touching[k]) {  // the contact has just ended: its history goes
          list.set_touching(k, 0);
          list.spring[k].setZero();
        }
        continue;
      }
      const double dist = std::sqrt(dist2);
      const Vec3 normal = Vec3(dx, dy, dz) / dist;
      const double rj = 0.5 * d[j];
      // A fixed base grain has infinite mass: the effective mass is the mobile grain's.
      const double m_eff = j < mobile ? g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]) : g.mass[i];
      const ContactGeometry geo{normal, reach - dist, contact_point_velocity(full, i, j, ri, rj, normal),
                                contact_point_velocity(half, i, j, ri, rj, normal) * step_dt};
      const ContactForce f = linear_spring_dashpot(coefficients(law, std::sqrt(m_eff)), geo, list.spring[k]);
      contribution[k] = {{f.force_on_i.x(), f.force_on_i.y(), f.force_on_i.z()},
                         {f.torque_per_radius.x(), f.torque_per_radius.y(), f.torque_per_radius.z()}};
      if (!touching[k]) list.set_touching(k, 1);
    }
  }
}

void PairForces::gather(const VerletList& list, Grains& g) const {
  const std::uint32_t *row = list.row_start.data(), *col = list.col_start.data(), *col_pair = list.col_pair.data();
  const std::uint8_t *touching = list.touching.data(), *col_touching = list.col_touching.data();
  const PairContribution* contrib = contribution.data();
  double *fx = g.fx.data(), *fy = g.fy.data(), *fz = g.fz.data(), *tx = g.tx.data(), *ty = g.ty.data(),
         *tz = g.tz.data();
  const double* d = g.diameter.data();
  const long n = static_cast<long>(g.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    double f[3] = {0, 0, 0}, c[3] = {0, 0, 0};
    bool any = false;
    for (std::uint32_t k = row[i], end = row[i + 1]; k < end; ++k) {
      if (!touching[k]) continue;
      const PairContribution& p = contrib[k];
      f[0] += p.force[0], f[1] += p.force[1], f[2] += p.force[2];
      c[0] += p.torque[0], c[1] += p.torque[1], c[2] += p.torque[2];
      any = true;
    }
    for (std::uint32_t q = col[i], end = col[i + 1]; q < end; ++q) {
      if (!col_touching[q]) continue;
      const PairContribution& p = contrib[col_pair[q]];
      f[0] -= p.force[0], f[1] -= p.force[1], f[2] -= p.force[2];
      c[0] += p.torque[0], c[1] += p.torque[1], c[2] += p.torque[2];
      any = true;
    }
    if (!any) continue;  // adding zeros would change nothing (sums start from +0)
    const double r = 0.5 * d[i];
    fx[i] += f[0], fy[i] += f[1], fz[i] += f[2];
    tx[i] += r * c[0], ty[i] += r * c[1], tz[i] += r * c[2];
  }
}

std::size_t PairForces::contact_count(const VerletList& list) {
  std::size_t count = 0;
  for (auto t : list.touching) count += t;
  return count;
}

}  // namespace flatchute
