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

#pragma omp parallel
  {
    // Each grain's wall forces are its own, so blocks of grains go in any order. In a block: a
    // branch-free screen per wall (most grains touch none), then for each wall the contact law over
    // the grains that passed, in vector lanes, then the results applied: every grain gets its base,
    // left and right contributions in that order.
    const double *y = g.y.data(), *z = g.z.data(), *d = g.diameter.data(), *mass = g.mass.data();
    double *fx = g.fx.data(), *fy = g.fy.data(), *fz = g.fz.data(), *tx = g.tx.data(), *ty = g.ty.data(),
           *tz = g.tz.data();
    const double *vx = g.vx.data(), *vy = g.vy.data(), *vz = g.vz.data(), *wx = g.wx.data(), *wy = g.wy.data(),
                 *wz = g.wz.data();
    const double *pvx = now.vx.data(), *pvy = now.vy.data(), *pvz = now.vz.data(), *pwx = now.wx.data(),
                 *pwy = now.wy.data(), *pwz = now.wz.data();
    const double width = box.width, dt = step_dt;
    const PairLaw wall_law = law;
    std::vector<long> passed[wall_count];
    std::vector<std::uint8_t> touch(static_cast<std::size_t>(screen_block));
    std::vector<double> out(static_cast<std::size_t>(12 * screen_block));  // force, torque, spring, force on wall
    for (auto& p : passed) p.resize(static_cast<std::size_t>(screen_block));
#pragma omp for schedule(static) nowait
    for (long i0 = 0; i0 < n; i0 += screen_block) {
      const long i1 = std::min(n, i0 + screen_block);
      for (int w = 0; w < walls; ++w) {
        // Signed distance from the centre to the plane, and the unit normal pointing into the wall.
        const double* coordinate = w == base_wall ? z : y;
        const double sign = w == right_wall ? -1.0 : 1.0, offset = w == right_wall ? width : 0.0;
        const Triple normal = w == base_wall ? Triple{0, 0, -1} : Triple{0, w == left_wall ? -1.0 : 1.0, 0};
        const std::uint8_t* __restrict was_touching = touching[w].data();
        long* __restrict which = passed[w].data();
        std::size_t count = 0;
        for (long i = i0; i < i1; ++i) {
          which[count] = i;
          count += static_cast<std::size_t>((offset + sign * coordinate[i] < 0.5 * d[i]) | (was_touching[i] != 0));
        }
        std::uint8_t* __restrict touch_out = touch.data();
        double* __restrict o = out.data();
        const double* __restrict history = spring[w].data()->data();
        static_assert(sizeof(Vec3) == 3 * sizeof(double));
        const long block = screen_block;
#pragma omp simd
        for (std::size_t c = 0; c < count; ++c) {
          const long i = which[c];
          const double r = 0.5 * d[i], overlap = r - (offset + sign * coordinate[i]);
          const bool touches = overlap > 0;
          // The wall does not move: the contact point's velocity is the grain's, v + ω × (r n).
          const Triple v_now = Triple{pvx[i], pvy[i], pvz[i]} + cross(r * Triple{pwx[i], pwy[i], pwz[i]}, normal);
          const Triple v_half = Triple{vx[i], vy[i], vz[i]} + cross(r * Triple{wx[i], wy[i], wz[i]}, normal);
          Triple s{history[3 * i], history[3 * i + 1], history[3 * i + 2]};
          const ContactPush f =
              linear_spring_dashpot(coefficients(wall_law, std::sqrt(mass[i])), normal, overlap, v_now, dt * v_half, s);
          // Not touching (any more): no force, and the history goes.
          const Triple none{0, 0, 0}, force = select(touches, f.force_on_i, none);
          const Triple torque = select(touches, r * f.torque_per_radius, none), kept = select(touches, s, none);
          touch_out[c] = touches;
          const double values[12] = {force.x, force.y, force.z, torque.x, torque.y, torque.z,
                                     kept.x,  kept.y,  kept.z,  -force.x,  -force.y,  -force.z};
          for (int a = 0; a < 12; ++a) o[a * block + static_cast<long>(c)] = values[a];
        }
        for (std::size_t c = 0; c < count; ++c) {
          const long i = which[c];
          auto value = [&](int a) { return o[a * block + static_cast<long>(c)]; };
          touching[w][i] = touch_out[c];
          spring[w][i] = Vec3(value(6), value(7), value(8));
          force_on_wall[w][i] = Vec3(value(9), value(10), value(11));
          if (!touch_out[c]) continue;
          fx[i] += value(0), fy[i] += value(1), fz[i] += value(2);
          tx[i] += value(3), ty[i] += value(4), tz[i] += value(5);
        }
      }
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
