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

void PairForces::bin_slabs(const Grains& g, const VerletList& list, const Channel& box) {
  const std::size_t n = g.size();
  const double skin = list.skin();
  const std::vector<double>& y = list.reference_y();
  if (slab_of_.size() != n) {  // the grains (and so their largest diameter) are those of the run: once
    double d_max = 0;
    for (double d : g.diameter) d_max = std::max(d_max, d);
    slabs_ = std::max(1, static_cast<int>(box.width / (2 * (d_max + skin))));
    if (box.periodic_y && slabs_ % 2 == 1) slabs_ = slabs_ > 1 ? slabs_ - 1 : 1;  // the colours must alternate around
    slab_of_.resize(n);
    slab_grains_.resize(n);
  }
  const double width = box.width / slabs_;
  slab_start_.assign(static_cast<std::size_t>(slabs_) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    slab_of_[i] = static_cast<std::uint32_t>(std::clamp(static_cast<int>(std::floor(y[i] / width)), 0, slabs_ - 1));
    ++slab_start_[slab_of_[i] + 1];
  }
  for (int s = 0; s < slabs_; ++s) slab_start_[s + 1] += slab_start_[s];
  slab_fill_.assign(slab_start_.begin(), slab_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) slab_grains_[slab_fill_[slab_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void PairForces::pack_positions(const Grains& g) {
  packed_.resize(g.size());
  const long n = static_cast<long>(g.size());
  const double *x = g.x.data(), *y = g.y.data(), *z = g.z.data(), *d = g.diameter.data();
  PackedGrain* packed = packed_.data();
#pragma omp parallel for simd schedule(static)
  for (long i = 0; i < n; ++i)
    packed[i] = {static_cast<float>(x[i]), static_cast<float>(y[i]), static_cast<float>(z[i]),
                 static_cast<float>(0.5 * d[i])};
}

void PairForces::add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                            double step_dt, VerletList& list) {
  if (list.generation() != binned_generation_) bin_slabs(g, list, box), binned_generation_ = list.generation();
  pack_positions(g);
  const std::vector<double>* half[6] = {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz};
  const std::vector<double>* full[6] = {&now.vx, &now.vy, &now.vz, &now.wx, &now.wy, &now.wz};
  const std::size_t mobile = g.mobile_count;
  const Channel cell = box;

  // A pair that passed the screen: the exact test, and the contact law when it touches.
  auto contact = [&](std::uint32_t i, std::uint32_t k) {
    const std::uint32_t j = list.partner[k];
    const double dx = cell.dx(g.x[j] - g.x[i]), dy = cell.dy(g.y[j] - g.y[i]), dz = g.z[j] - g.z[i];
    const double dist2 = dx * dx + dy * dy + dz * dz, ri = 0.5 * g.diameter[i], rj = 0.5 * g.diameter[j];
    const double reach = ri + rj;
    Vec3& spring = list.spring[k];
    if (dist2 >= reach * reach) {  // not in contact; if it was, the contact has just ended and its history goes
      list.touching[k] = 0;
      spring.setZero();
      return;
    }
    const double dist = std::sqrt(dist2);
    const Vec3 normal = Vec3(dx, dy, dz) / dist;
    // A fixed base grain has infinite mass: the effective mass is the mobile grain's.
    const double mi = g.mass[i], mj = g.mass[j];
    const double m_eff = j < mobile ? mi * mj / (mi + mj) : mi;
    const ContactGeometry geo{normal, reach - dist, contact_point_velocity(full, i, j, ri, rj, normal),
                              contact_point_velocity(half, i, j, ri, rj, normal) * step_dt};
    const ContactForce f = linear_spring_dashpot(coefficients(law, std::sqrt(m_eff)), geo, spring);
    list.touching[k] = 1;
    g.fx[i] += f.force_on_i.x(), g.fy[i] += f.force_on_i.y(), g.fz[i] += f.force_on_i.z();
    g.fx[j] -= f.force_on_i.x(), g.fy[j] -= f.force_on_i.y(), g.fz[j] -= f.force_on_i.z();
    g.tx[i] += ri * f.torque_per_radius.x(), g.ty[i] += ri * f.torque_per_radius.y(),
        g.tz[i] += ri * f.torque_per_radius.z();
    g.tx[j] += rj * f.torque_per_radius.x(), g.ty[j] += rj * f.torque_per_radius.y(),
        g.tz[j] += rj * f.torque_per_radius.z();
  };

#pragma omp parallel
  {
    // The screen keeps its few values in registers: scalars and pointers of the thread's own, and
    // no call inside (the contacts that pass it are handled afterwards, in the same order).
    const std::uint32_t *row = list.row_start.data(), *partner = list.partner.data();
    const std::uint32_t *slab_start = slab_start_.data(), *slab_grains = slab_grains_.data();
    const PackedGrain* packed = packed_.data();
    const std::uint8_t* touching = list.touching.data();
    const float length = static_cast<float>(box.length), width = static_cast<float>(box.width);
    const bool periodic_y = box.periodic_y;
    const int slabs = slabs_;
    std::vector<std::uint32_t> passed_i, passed_k;  // pairs that passed, in the order they were met
    auto handle_passed = [&](std::size_t count) {
      for (std::size_t c = 0; c < count; ++c) contact(passed_i[c], passed_k[c]);
    };
    for (int colour = 0; colour < 2; ++colour) {
      // Static: each thread keeps the same band of grains (the sort is y-major) as in the other loops,
      // so the grains' cache lines do not travel between cores from one loop to the next.
#pragma omp for schedule(static)
      for (int s = colour; s < slabs; s += 2) {
        std::size_t count = 0;
        for (std::uint32_t q = slab_start[s]; q < slab_start[s + 1]; ++q) {
          const std::uint32_t i = slab_grains[q], first = row[i], end = row[i + 1];
          if (passed_k.size() < count + (end - first)) {
            handle_passed(count), count = 0;
            passed_i.resize(std::max<std::size_t>(end - first, 1024)), passed_k.resize(passed_i.size());
          }
          const PackedGrain pi = packed[i];
          for (std::uint32_t k = first; k < end; ++k) {
            // In single precision: a pair passes when it may touch (the margin covers the rounding of
            // the packed positions, ~1e-5 D) or touched at the last evaluation. Written always, kept
            // when it passed: no branch.
            const PackedGrain pj = packed[partner[k]];
            float sx = pj.x - pi.x, sy = pj.y - pi.y;
            sx = sx > 0.5f * length ? sx - length : (sx < -0.5f * length ? sx + length : sx);
            if (periodic_y) sy = sy > 0.5f * width ? sy - width : (sy < -0.5f * width ? sy + width : sy);
            const float sz = pj.z - pi.z, reach = pi.r + pj.r + screen_margin;
            const bool may_touch = sx * sx + sy * sy + sz * sz < reach * reach;
            passed_i[count] = i, passed_k[count] = k;
            count += static_cast<std::size_t>(may_touch | (touching[k] != 0));
          }
        }
        handle_passed(count);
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
