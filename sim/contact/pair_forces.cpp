#include "contact/pair_forces.hpp"

#include <algorithm>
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

void PairForces::bin_slabs(const Grains& g, const Channel& box) {
  const std::size_t n = g.size();
  if (slab_of_.size() != n) {  // the grains (and so their largest diameter) are those of the run: once
    double d_max = 0;
    for (double d : g.diameter) d_max = std::max(d_max, d);
    slabs_ = std::max(1, static_cast<int>(box.width / (2 * d_max)));
    if (box.periodic_y && slabs_ % 2 == 1) slabs_ = slabs_ > 1 ? slabs_ - 1 : 1;  // the colours must alternate around
    slab_of_.resize(n);
    slab_grains_.resize(n);
  }
  const double width = box.width / slabs_;
  slab_start_.assign(static_cast<std::size_t>(slabs_) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    slab_of_[i] = static_cast<std::uint32_t>(std::clamp(static_cast<int>(std::floor(g.y[i] / width)), 0, slabs_ - 1));
    ++slab_start_[slab_of_[i] + 1];
  }
  for (int s = 0; s < slabs_; ++s) slab_start_[s + 1] += slab_start_[s];
  slab_fill_.assign(slab_start_.begin(), slab_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) slab_grains_[slab_fill_[slab_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void PairForces::add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                            double step_dt, VerletList& list) {
  bin_slabs(g, box);
  const std::vector<double>* half[6] = {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz};
  const std::vector<double>* full[6] = {&now.vx, &now.vy, &now.vz, &now.wx, &now.wy, &now.wz};
  // The hot loop is the distance test of pairs that do not touch: plain scalars and pointers, so that
  // nothing is reloaded after the (rare) writes of a contact.
  const double *x = g.x.data(), *y = g.y.data(), *z = g.z.data(), *d = g.diameter.data(), *mass = g.mass.data();
  double *fx = g.fx.data(), *fy = g.fy.data(), *fz = g.fz.data(), *tx = g.tx.data(), *ty = g.ty.data(),
         *tz = g.tz.data();
  const std::uint32_t *row = list.row_start.data(), *partner = list.partner.data();
  std::uint8_t* touching = list.touching.data();
  Vec3* springs = list.spring.data();
  const Channel cell = box;
  const std::size_t mobile = g.mobile_count;
  for (int colour = 0; colour < 2; ++colour) {
    // Static: each thread keeps the same band of grains (the sort is y-major) as in the other loops,
    // so the grains' cache lines do not travel between cores from one loop to the next.
#pragma omp parallel for schedule(static)
    for (int s = colour; s < slabs_; s += 2) {
      for (std::uint32_t q = slab_start_[s]; q < slab_start_[s + 1]; ++q) {
        const std::uint32_t i = slab_grains_[q];
        const double xi = x[i], yi = y[i], zi = z[i], ri = 0.5 * d[i];
        for (std::uint32_t k = row[i], end = row[i + 1]; k < end; ++k) {
          const std::uint32_t j = partner[k];
          const double dx = cell.dx(x[j] - xi), dy = cell.dy(y[j] - yi), dz = z[j] - zi;
          const double dist2 = dx * dx + dy * dy + dz * dz, reach = ri + 0.5 * d[j];
          if (dist2 >= reach * reach) {
            if (touching[k]) {  // the contact has just ended: its history goes
              touching[k] = 0;
              springs[k].setZero();
            }
            continue;
          }
          const double dist = std::sqrt(dist2), rj = 0.5 * d[j];
          const Vec3 normal = Vec3(dx, dy, dz) / dist;
          // A fixed base grain has infinite mass: the effective mass is the mobile grain's.
          const double m_eff = j < mobile ? mass[i] * mass[j] / (mass[i] + mass[j]) : mass[i];
          const ContactGeometry geo{normal, reach - dist, contact_point_velocity(full, i, j, ri, rj, normal),
                                    contact_point_velocity(half, i, j, ri, rj, normal) * step_dt};
          const ContactForce f = linear_spring_dashpot(coefficients(law, std::sqrt(m_eff)), geo, springs[k]);
          touching[k] = 1;
          fx[i] += f.force_on_i.x(), fy[i] += f.force_on_i.y(), fz[i] += f.force_on_i.z();
          fx[j] -= f.force_on_i.x(), fy[j] -= f.force_on_i.y(), fz[j] -= f.force_on_i.z();
          tx[i] += ri * f.torque_per_radius.x(), ty[i] += ri * f.torque_per_radius.y(), tz[i] += ri * f.torque_per_radius.z();
          tx[j] += rj * f.torque_per_radius.x(), ty[j] += rj * f.torque_per_radius.y(), tz[j] += rj * f.torque_per_radius.z();
        }
      }
    }
  }
}

std::size_t PairForces::contact_count(const VerletList& list) {
  std::size_t count = 0;
  for (auto t : list.touching) count += t;
  return count;
}

}  // namespace flatchute
