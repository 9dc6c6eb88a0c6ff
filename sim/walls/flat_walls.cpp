#include "walls/flat_walls.hpp"

#include <algorithm>
#include <cmath>

#include "contact/spring_dashpot.hpp"

namespace flatchute {

void FlatWalls::resize(std::size_t grains) {
  for (int w = 0; w < wall_count; ++w) {
    spring[w].resize(grains, Vec3::Zero());
    force_on_wall[w].resize(grains, Vec3::Zero());
    touching[w].resize(grains, 0);
  }
}

void FlatWalls::add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                           double step_dt) {
  const long n = static_cast<long>(g.mobile_count);
  const int walls = side_walls ? wall_count : 1;
  static const Vec3 into_wall[wall_count] = {Vec3(0, 0, -1), Vec3(0, -1, 0), Vec3(0, 1, 0)};

  // Grain i against every wall it touches or touched at the last evaluation.
  auto contacts = [&](long i) {
    const double r = 0.5 * g.diameter[i];
    // Signed distance from the centre to each plane, and the unit normal pointing into the wall.
    const double distance[wall_count] = {g.z[i], g.y[i], box.width - g.y[i]};
    for (int w = 0; w < walls; ++w) {
      const double overlap = r - distance[w];
      if (overlap <= 0) {
        if (touching[w][i]) {  // the contact has just ended: its history goes
          spring[w][i].setZero();
          force_on_wall[w][i].setZero();
          touching[w][i] = 0;
        }
        continue;
      }
      touching[w][i] = 1;
      const Vec3& n_w = into_wall[w];
      // The wall does not move: the contact point's velocity is the grain's, v + ω × (r n).
      const Vec3 v_now = Vec3(now.vx[i], now.vy[i], now.vz[i]) + (r * Vec3(now.wx[i], now.wy[i], now.wz[i])).cross(n_w);
      const Vec3 v_half = Vec3(g.vx[i], g.vy[i], g.vz[i]) + (r * Vec3(g.wx[i], g.wy[i], g.wz[i])).cross(n_w);
      const ContactGeometry geo{n_w, overlap, v_now, v_half * step_dt};
      const ContactForce f = linear_spring_dashpot(coefficients(law, std::sqrt(g.mass[i])), geo, spring[w][i]);
      g.fx[i] += f.force_on_i.x(), g.fy[i] += f.force_on_i.y(), g.fz[i] += f.force_on_i.z();
      g.tx[i] += r * f.torque_per_radius.x(), g.ty[i] += r * f.torque_per_radius.y(),
          g.tz[i] += r * f.torque_per_radius.z();
      force_on_wall[w][i] = -f.force_on_i;
    }
  };

#pragma omp parallel
  {
    // A branch-free screen first (most grains touch no wall), then the grains that passed: each
    // grain's wall forces are its own, so the order between grains does not matter.
    const double *y = g.y.data(), *z = g.z.data(), *d = g.diameter.data();
    const std::uint8_t *on_base = touching[base_wall].data(), *on_left = touching[left_wall].data(),
                       *on_right = touching[right_wall].data();
    const double width = box.width;
    const bool sides = side_walls;
    std::vector<long> passed;
#pragma omp for schedule(static) nowait
    for (long i0 = 0; i0 < n; i0 += screen_block) {
      const long i1 = std::min(n, i0 + screen_block);
      passed.resize(static_cast<std::size_t>(screen_block));
      std::size_t count = 0;
      for (long i = i0; i < i1; ++i) {
        const double r = 0.5 * d[i];
        const bool near_side = sides & ((y[i] < r) | (width - y[i] < r) | (on_left[i] != 0) | (on_right[i] != 0));
        passed[count] = i;
        count += static_cast<std::size_t>((z[i] < r) | (on_base[i] != 0) | near_side);
      }
      for (std::size_t c = 0; c < count; ++c) contacts(passed[c]);
    }
  }
}

std::size_t FlatWalls::contact_count(const Grains& g) const {
  std::size_t count = 0;
  for (int w = 0; w < wall_count; ++w)
    for (std::size_t i = 0; i < g.mobile_count; ++i)
      count += touching[w][i];
  return count;
}

void FlatWalls::permute(const std::vector<std::uint32_t>& new_to_old) {
  auto apply = [&](auto& a) {
    const auto old = a;
    for (std::size_t i = 0; i < new_to_old.size(); ++i) a[i] = old[new_to_old[i]];
  };
  for (int w = 0; w < wall_count; ++w) apply(spring[w]), apply(force_on_wall[w]), apply(touching[w]);
}

}  // namespace flatchute
