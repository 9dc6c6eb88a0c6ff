#include "walls/flat_walls.hpp"

#include <algorithm>
#include <cmath>

#include "contact/spring_dashpot.hpp"

namespace flatchute {

void FlatWalls::resize(std::size_t grains) {
  for (int w = 0; w < wall_count; ++w) {
    history[w].resize(grains);
    touching[w].resize(grains, 0);
  }
}

namespace {
// Covers the rounding of the positions' updates between two gatherings (D).
constexpr double rounding_margin = 1e-9;
//! Signed distance from the centre of grain i to wall w's plane (D).
double wall_distance(const Grains& g, const Channel& box, std::uint32_t i, int w) {
  return w == base_wall ? g.z[i] : (w == left_wall ? g.y[i] : box.width - g.y[i]);
}
}  // namespace

void FlatWalls::reserve(int slots) {
  if (near_.size() < static_cast<std::size_t>(slots)) near_.resize(static_cast<std::size_t>(slots));
  if (contacts_.size() < static_cast<std::size_t>(slots)) contacts_.resize(static_cast<std::size_t>(slots));
}

void FlatWalls::gather_near_grains(const Grains& g, const Channel& box, int slot, IndexRange own) {
  NearGrains& mine = near_[static_cast<std::size_t>(slot)];
  std::vector<std::uint32_t>& near = mine.grains;
  near.clear();
  const std::uint8_t *on_base = touching[base_wall].data(), *on_left = touching[left_wall].data(),
                     *on_right = touching[right_wall].data();
  mine.begin = own.begin, mine.end = own.end;
  for (std::size_t i = own.begin; i < own.end; ++i) {
    const double reach = 0.5 * g.diameter[i] + near_set.skin + rounding_margin;
    const bool near_side =
        side_walls & ((g.y[i] < reach) | (box.width - g.y[i] < reach) | (on_left[i] != 0) | (on_right[i] != 0));
    if ((g.z[i] < reach) | (on_base[i] != 0) | near_side) near.push_back(static_cast<std::uint32_t>(i));
  }
}

FlatWalls::Plan FlatWalls::plan(const DisplacementRange& drift) const {
  // A grain comes closer to a wall by at most its displacement across the flow. (Another team, or
  // other shares, change a thread's block: add_forces gathers for it then.)
  return near_set.plan(std::sqrt(drift.across2), !near_valid_);
}

void FlatWalls::follow(const Plan& plan, int slots) {
  near_valid_ = true, gathered_for_ = slots;
  near_set.follow(plan);
  near_gatherings_ += plan.gather;
}

void FlatWalls::add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                           double step_dt, const Plan& plan, int slot, const GrainShare& share) {
  // Each thread looks after the grains of its block (those its next integration pass takes): no
  // thread reads what another wrote here, and none waits for another.
  // A thread whose block has changed since it gathered (the shares follow the threads' speeds)
  // gathers its near grains again, whatever the plan.
  const NearGrains& gathered = near_[static_cast<std::size_t>(slot)];
  const IndexRange own = share.mobile;
  if (plan.gather || gathered.begin != own.begin || gathered.end != own.end) gather_near_grains(g, box, slot, own);
  // As the pairs: screen -> evaluate -> scatter.
  Contacts& mine = contacts_[static_cast<std::size_t>(slot)];
  const std::size_t count = screen(g, box, gathered.grains, mine);
  evaluate(g, now, box, law, step_dt, mine, count);
  scatter(g, mine);
  // A bumpy base's grains, with the forces the mobile grains exerted on them: every pair force is in
  // by now, and the next step's pass sets them to zero.
  mine.fixed_grains.clear();
  for (std::size_t i = share.fixed.begin; i < share.fixed.end; ++i)
    mine.fixed_grains.push_back({static_cast<std::uint32_t>(i), base_wall, Vec3(g.x[i], g.y[i], g.z[i]),
                                 Vec3(g.fx[i], g.fy[i], g.fz[i])});
}

std::size_t FlatWalls::screen(const Grains& g, const Channel& box, const std::vector<std::uint32_t>& near,
                              Contacts& mine) const {
  // The (grain, wall) pairs that touch or touched at the last evaluation, from a screen of the near
  // grains without a branch (most of them touch no wall), as i << 2 | wall, in grain then wall order.
  const int walls = side_walls ? wall_count : 1;
  std::vector<std::uint32_t>& contacts = mine.pairs;
  if (contacts.size() < wall_count * near.size()) contacts.resize(wall_count * near.size());
  std::size_t count = 0;
  for (const std::uint32_t i : near) {
    const double r = 0.5 * g.diameter[i];
    for (int w = 0; w < walls; ++w) {
      contacts[count] = i << 2 | static_cast<std::uint32_t>(w);
      count += static_cast<std::size_t>((r - wall_distance(g, box, i, w) > 0) | (touching[w][i] != 0));
    }
  }
  return count;
}

void FlatWalls::evaluate(const Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                         double step_dt, Contacts& mine, std::size_t count) {
  // The unit normal pointing into the wall.
  static const Vec3 into_wall[wall_count] = {Vec3(0, 0, -1), Vec3(0, -1, 0), Vec3(0, 1, 0)};
  mine.touched.clear(), mine.torque_per_radius.clear();
  for (std::size_t q = 0; q < count; ++q) {
    const std::uint32_t i = mine.pairs[q] >> 2;
    const int w = static_cast<int>(mine.pairs[q] & 3);
    const double r = 0.5 * g.diameter[i], overlap = r - wall_distance(g, box, i, w);
    if (overlap <= 0) {  // it touched at the last evaluation and does no more: the history goes
      history[w][i] = {};
      touching[w][i] = 0;
      continue;
    }
    touching[w][i] = 1;
    const Vec3& n_w = into_wall[w];
    // The wall does not move: the contact point's velocity is the grain's, v + ω × (r n).
    const Vec3 v_now = Vec3(now.vx[i], now.vy[i], now.vz[i]) + (r * Vec3(now.wx[i], now.wy[i], now.wz[i])).cross(n_w);
    const Vec3 v_half = Vec3(g.vx[i], g.vy[i], g.vz[i]) + (r * Vec3(g.wx[i], g.wy[i], g.wz[i])).cross(n_w);
    const ContactGeometry geo{n_w, overlap, law.dashpot_half_step ? v_half : v_now, v_half * step_dt};
    const ContactCoefficients k = coefficients(law, damping_scale(grain_mass(g.diameter[i]), law.readings));
    const ContactForce f = linear_spring_dashpot(k, geo, history[w][i].spring, law.readings);
    mine.touched.push_back({i, w, Vec3(g.x[i], g.y[i], g.z[i]), -f.force_on_i});
    mine.torque_per_radius.push_back(f.torque_per_radius);
  }
}

void FlatWalls::scatter(Grains& g, const Contacts& mine) {
  // Each grain's wall forces are its own, so the order between grains does not matter; a grain's
  // come in wall order.
  for (std::size_t q = 0; q < mine.touched.size(); ++q) {
    const WallContact& c = mine.touched[q];
    const std::uint32_t i = c.grain;
    const Vec3 force = -c.force_on_wall, turn = 0.5 * g.diameter[i] * mine.torque_per_radius[q];
    g.fx[i] += force.x(), g.fy[i] += force.y(), g.fz[i] += force.z();
    g.tx[i] += turn.x(), g.ty[i] += turn.y(), g.tz[i] += turn.z();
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
  for (int w = 0; w < wall_count; ++w) reorder(history[w], new_to_old), reorder(touching[w], new_to_old);
  near_valid_ = false;
}

}  // namespace flatchute
