#include "contact/pair_forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>


#include "contact/spring_dashpot.hpp"

namespace flatchute {

namespace {
using Velocities = GrainVelocities;
//! Velocity of i's contact point relative to j's: v_i − v_j + (r_i ω_i + r_j ω_j) × n.
[[gnu::always_inline]] inline Triple contact_point_velocity(const Velocities& v, std::size_t i, std::size_t j,
                                                            double ri, double rj, const Triple& n) {
  const Triple vi{v.vx[i], v.vy[i], v.vz[i]}, vj{v.vx[j], v.vy[j], v.vz[j]};
  const Triple w = ri * Triple{v.wx[i], v.wy[i], v.wz[i]} + rj * Triple{v.wx[j], v.wy[j], v.wz[j]};
  return vi - vj + cross(w, n);
}
}  // namespace

float PairForces::screen_margin(const Channel& box, const std::vector<double>& reference_z, double skin) {
  // How far from 0 a coordinate can be: x is kept in [0, L), y within the walls or the period, z
  // within skin/2 of the build's (the rebuild test).
  double extent = std::max(box.length, box.width) + 1;
  for (const double z : reference_z) extent = std::max(extent, std::abs(z) + skin);
  // Packing rounds each coordinate by at most u·extent (u = 2⁻²⁴), a difference of two by u·extent
  // more; the nearest-image shift is exact (Sterbenz). So each component is off by 3u·extent, the
  // separation by √3 times that; the squares, the sum, r_i + r_j and the comparison add a few u of
  // quantities below 2 D (10u is ample).
  const double u = std::ldexp(1.0, -24);
  return static_cast<float>(2 * (3 * std::sqrt(3.0) * u * extent + 10 * u));
}

void PairForces::bin_slabs(const Grains& g, const VerletList& list, const Channel& box) {
  margin_ = screen_margin(box, list.reference_z(), list.skin());
  slabs_.bin(g, list.reference_y(), list.skin(), box);
  near_pairs_.resize(static_cast<std::size_t>(slabs_.slabs()));
}

void PairForces::reserve(std::size_t grains, int slots) {
  packed_.resize(grains);
  const auto t = static_cast<std::size_t>(slots);
  if (candidates_.size() < t) candidates_.resize(t);
  if (gather_room_.size() < t) gather_room_.resize(t);
}

DisplacementRange PairForces::pack_positions(const Grains& g, double step_dt, const GrainShare& share) {
  const double *x = g.x.data(), *y = g.y.data(), *z = g.z.data(), *d = g.diameter.data();
  const double *vx = g.vx.data(), *vy = g.vy.data(), *vz = g.vz.data();
  PackedGrain* packed = packed_.data();
  // Fixed base grains (v = 0) are in the range too.
  double slowest = std::numeric_limits<double>::infinity(), fastest = -slowest, across2 = 0;
  // The blocks of the integration pass (VelocityVerlet::advance): each thread packs the positions it
  // has just written.
  for (const IndexRange b : {share.mobile, share.fixed}) {
    const long begin = static_cast<long>(b.begin), end = static_cast<long>(b.end);
#pragma omp simd reduction(min : slowest) reduction(max : fastest, across2)
    for (long i = begin; i < end; ++i) {
      packed[i] = {static_cast<float>(x[i]), static_cast<float>(y[i]), static_cast<float>(z[i]),
                   static_cast<float>(0.5 * d[i])};
      slowest = std::min(slowest, vx[i]), fastest = std::max(fastest, vx[i]);
      across2 = std::max(across2, vy[i] * vy[i] + vz[i] * vz[i]);
    }
  }
  // No drift at the first evaluation (and no 0 · ∞ from a thread without grains).
  if (step_dt == 0) return {};
  return {slowest * step_dt, fastest * step_dt, across2 * step_dt * step_dt};
}

PairForces::Plan PairForces::plan(const DisplacementRange& drift, const VerletList& list) const {
  // Two grains close in by at most twice the largest displacement about the common drift.
  const bool bin = list.generation() != binned_generation_;
  const NearSet::Plan near = near_.plan(2 * std::sqrt(drift.drift2()), bin);
  return {bin, near.gather, near.closing};
}

void PairForces::gather_near_pairs(const VerletList& list, const Channel& box, int slot,
                                   const SlabSchedule::Bands& bands) {
  // Twice the margin: the packed positions' rounding, once now and once at the screen.
  const float extra = static_cast<float>(near_.skin) + 2 * margin_;
  const float length = static_cast<float>(box.length), width = static_cast<float>(box.width);
  const bool periodic_y = box.periodic_y;
  const PackedGrain* packed = packed_.data();
  const std::uint32_t *partner = list.partner.data(), *row_start = list.row_start.data();
  const std::uint8_t* touching = list.touching.data();
  const std::uint32_t* slab_of = slabs_.slab_of_data();
  const std::uint32_t* slab_grains = slabs_.grains().data();
  SlabNearPairs& room = gather_room_[static_cast<std::size_t>(slot)];
  auto gather_slab = [&](int s) {
    std::size_t listed = 0;
    for (std::uint32_t q = slabs_.first(s); q < slabs_.first(s + 1); ++q)
      listed += row_start[slab_grains[q] + 1] - row_start[slab_grains[q]];
    if (room.own.word.size() < listed) room.own.word.resize(listed), room.own.j.resize(listed);
    std::uint64_t* __restrict word = room.own.word.data();
    std::uint32_t* __restrict near_j = room.own.j.data();
    std::size_t count = 0;
    for (std::uint32_t q = slabs_.first(s); q < slabs_.first(s + 1); ++q) {
      const std::uint32_t i = slab_grains[q];
      const PackedGrain pi = packed[i];
      for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
        // Written always, kept when near: no branch.
        const std::uint32_t j = partner[k];
        const PackedGrain pj = packed[j];
        const float reach = pi.r + pj.r + extra;
        word[count] = static_cast<std::uint64_t>(i) << 32 | k, near_j[count] = j;
        count += static_cast<std::size_t>((separation2(pi, pj, length, width, periodic_y) < reach * reach) |
                                          (touching[k] != 0));
      }
    }
    // The near pairs the slab hands down (SlabSchedule::hands_down) go to the slab below's handling:
    // the others stay in place, those go to a room of their own (written to both, kept in one: no
    // branch).
    if (room.down.word.size() < count) room.down.word.resize(count), room.down.j.resize(count);
    std::uint64_t* __restrict down_word = room.down.word.data();
    std::uint32_t* __restrict down_j = room.down.j.data();
    std::size_t own = 0, down = 0;
    for (std::size_t q = 0; q < count; ++q) {
      const std::uint64_t w = word[q];
      const std::uint32_t j = near_j[q];
      const bool handed_down = slabs_.hands_down(static_cast<std::uint32_t>(s), slab_of[j]);
      word[own] = w, near_j[own] = j, down_word[down] = w, down_j[down] = j;  // own ≤ q: read already
      own += static_cast<std::size_t>(!handed_down), down += static_cast<std::size_t>(handed_down);
    }
    SlabNearPairs& near = near_pairs_[static_cast<std::size_t>(s)];
    near.own.word.assign(word, word + own), near.own.j.assign(near_j, near_j + own);
    near.down.word.assign(down_word, down_word + down), near.down.j.assign(down_j, down_j + down);
  };
  // The slabs this thread screens next (add_forces). What a band's first slab hands down is screened
  // with the slab below it, the last of another thread's band, among the odd slabs: once this thread
  // has announced its first even slab done, after its gathering.
  for (int colour = 0; colour < 2; ++colour) {
    const SlabSchedule::Steps mine = bands[static_cast<std::size_t>(colour)];
    for (int s = mine.begin; s < mine.end; s += 2) gather_slab(s);
  }
}

template <class Flush>
void PairForces::screen(const PairView& v, const NearPairs& pairs, Candidates& c, std::size_t& count, Flush&& flush) const {
  const std::uint64_t* near = pairs.word.data();
  const std::uint32_t* near_j = pairs.j.data();
  const std::size_t near_count = pairs.word.size();
  const PackedGrain* packed = v.packed;
  const std::uint8_t* touching = v.touching;
  const float length = static_cast<float>(v.length), width = static_cast<float>(v.width), margin = v.margin;
  const bool periodic_y = v.periodic_y;
  for (std::size_t chunk = 0; chunk < near_count; chunk += screen_chunk) {
    if (count + screen_chunk > c.capacity()) {
      flush(), count = 0;
      if (c.capacity() < candidate_room) c.reserve(candidate_room);
    }
    const std::size_t chunk_end = std::min(near_count, chunk + screen_chunk);
    std::size_t n = count;
    for (std::size_t p = chunk; p < chunk_end; ++p) {
      // In single precision: a pair passes when it may touch (the margin covers the rounding of the
      // packed positions, ~1e-5 D) or touched at the last evaluation. Written always, kept when it
      // passed: no branch.
      const std::uint64_t word = near[p];
      const auto k = static_cast<std::uint32_t>(word);
      const PackedGrain pi = packed[word >> 32], pj = packed[near_j[p]];
      const float reach = pi.r + pj.r + margin;
      const bool may_touch = separation2(pi, pj, length, width, periodic_y) < reach * reach;
      c.passed[n] = word, c.passed_j[n] = near_j[p];
      n += static_cast<std::size_t>(may_touch | (touching[k] != 0));
    }
    count = n;
  }
}

//! What the contact law reads of the grains and of the step, copied into the caller's locals: the
//! byte stores to `touching` may alias anything reached through a pointer of the PairView.
struct PairForces::LawInputs {
  const double *x, *y, *z, *d, *history;
  Velocities half, dashpot;
  double length, width, dt;
  bool periodic_y;
  std::size_t mobile;
  PairLaw law;
  explicit LawInputs(const PairView& v)
      : x(v.x), y(v.y), z(v.z), d(v.d), history(v.history->spring.data()), half(v.half), dashpot(v.dashpot),
        length(v.length), width(v.width), dt(v.dt), periodic_y(v.periodic_y), mobile(v.mobile), law(v.law) {}
};

struct PairForces::Contact {
  bool touch;
  double ri, rj;                 //!< the grains' radii (D)
  Triple force_i, turn, spring;  //!< force on i (mg), torque per unit radius (mg), spring kept (D)
};

//! The contact law on listed pair k, grains i and j: whether they touch and, if they do, the force on
//! i, the torque per unit radius and the spring to keep; none of these (zero) if they do not.
template <LawReadings R>
[[gnu::always_inline]] inline PairForces::Contact PairForces::contact(const LawInputs& in, std::int64_t i,
                                                                      std::int64_t j, std::int64_t k) {
  const double dx = Channel::nearest(in.x[j] - in.x[i], in.length), dy_raw = in.y[j] - in.y[i], dz = in.z[j] - in.z[i];
  const double dy = in.periodic_y ? Channel::nearest(dy_raw, in.width) : dy_raw;
  const double dist2 = dx * dx + dy * dy + dz * dz, ri = 0.5 * in.d[i], rj = 0.5 * in.d[j];
  const double reach = ri + rj;
  const bool touch = dist2 < reach * reach;
  const double dist = std::sqrt(dist2);
  // A fixed base grain has infinite mass: the effective mass is the mobile grain's.
  const double mi = grain_mass(in.d[i]), mj = grain_mass(in.d[j]);
  const double m_eff = j < static_cast<std::int64_t>(in.mobile) ? mi * mj / (mi + mj) : mi;
  const Triple normal = Triple{dx, dy, dz} / dist;
  const Triple step_displacement = in.dt * contact_point_velocity(in.half, i, j, ri, rj, normal);
  Triple spring{in.history[3 * k], in.history[3 * k + 1], in.history[3 * k + 2]};
  const ContactPush f =
      linear_spring_dashpot<R>(coefficients(in.law, damping_scale(m_eff, R)), normal, reach - dist,
                               contact_point_velocity(in.dashpot, i, j, ri, rj, normal), step_displacement, spring);
  // Not touching (any more): no force, and the history goes.
  const Triple none{0, 0, 0};
  return {touch, ri, rj, select(touch, f.force_on_i, none), select(touch, f.torque_per_radius, none),
          select(touch, spring, none)};
}

void PairForces::evaluate(const PairView& v, Candidates& c, std::size_t count) {
  with_readings(v.law.readings, [&]<LawReadings R>() { evaluate_as<R>(v, c, count); });
}

template <LawReadings R>
void PairForces::evaluate_as(const PairView& v, Candidates& c, std::size_t count) {
  // The screen wrote (i, k) and j of each pair; the contact law's lanes want each index in 64 bits.
  {
    const std::uint64_t* __restrict passed = c.passed.data();
    const std::uint32_t* __restrict passed_j = c.passed_j.data();
    std::int64_t *__restrict pi = c.i.data(), *__restrict pj = c.j.data(), *__restrict pk = c.k.data();
    for (std::size_t q = 0; q < count; ++q) {
      pi[q] = static_cast<std::int64_t>(passed[q] >> 32), pk[q] = static_cast<std::uint32_t>(passed[q]),
      pj[q] = passed_j[q];
    }
  }
  const std::int64_t *__restrict ci = c.i.data(), *__restrict cj = c.j.data(), *__restrict ck = c.k.data();
  std::int64_t* __restrict touch_out = c.touch.data();
  double *__restrict force[3] = {c.force[0].data(), c.force[1].data(), c.force[2].data()};
  double *__restrict torque_i[3] = {c.torque_i[0].data(), c.torque_i[1].data(), c.torque_i[2].data()};
  double *__restrict torque_j[3] = {c.torque_j[0].data(), c.torque_j[1].data(), c.torque_j[2].data()};
  double *__restrict spring_out[3] = {c.spring[0].data(), c.spring[1].data(), c.spring[2].data()};
  const LawInputs in(v);
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const Contact p = contact<R>(in, ci[q], cj[q], ck[q]);
    touch_out[q] = p.touch;
    force[0][q] = p.force_i.x, force[1][q] = p.force_i.y, force[2][q] = p.force_i.z;
    torque_i[0][q] = p.ri * p.turn.x, torque_i[1][q] = p.ri * p.turn.y, torque_i[2][q] = p.ri * p.turn.z;
    torque_j[0][q] = p.rj * p.turn.x, torque_j[1][q] = p.rj * p.turn.y, torque_j[2][q] = p.rj * p.turn.z;
    spring_out[0][q] = p.spring.x, spring_out[1][q] = p.spring.y, spring_out[2][q] = p.spring.z;
  }
}

void PairForces::scatter(const PairView& v, Candidates& c, std::size_t count) {
  // In candidate order. Two loops, each with few enough pointers to keep them all in registers; every
  // grain array still receives its terms in candidate order.
  const std::int64_t *__restrict ci = c.i.data(), *__restrict cj = c.j.data(), *__restrict ck = c.k.data();
  const std::int64_t* __restrict touch_out = c.touch.data();
  const double *__restrict force[3] = {c.force[0].data(), c.force[1].data(), c.force[2].data()};
  const double *__restrict torque_i[3] = {c.torque_i[0].data(), c.torque_i[1].data(), c.torque_i[2].data()};
  const double *__restrict torque_j[3] = {c.torque_j[0].data(), c.torque_j[1].data(), c.torque_j[2].data()};
  const double *__restrict spring_out[3] = {c.spring[0].data(), c.spring[1].data(), c.spring[2].data()};
  std::uint8_t* __restrict touched = v.touching;
  double* __restrict history_out = v.history->spring.data();  // flat: ContactHistory holds its values alone
  for (std::size_t q = 0; q < count; ++q) {
    const std::int64_t k = ck[q];
    touched[k] = static_cast<std::uint8_t>(touch_out[q]);
    for (int a = 0; a < 3; ++a) history_out[3 * k + a] = spring_out[a][q];
  }
  // Grain i's terms are summed over its row's touching pairs, which come one after the other, and
  // added once the row ends (wherever the batches split, so the sums do not depend on them).
  double *__restrict fx = v.fx, *__restrict fy = v.fy, *__restrict fz = v.fz;
  double *__restrict tx = v.tx, *__restrict ty = v.ty, *__restrict tz = v.tz;
  RowSum row = c.row;
  for (std::size_t q = 0; q < count; ++q) {
    if (!touch_out[q]) continue;
    const std::int64_t j = cj[q];
    row.add(ci[q], force[0][q], force[1][q], force[2][q], torque_i[0][q], torque_i[1][q], torque_i[2][q], fx, fy, fz,
            tx, ty, tz);
    fx[j] -= force[0][q], fy[j] -= force[1][q], fz[j] -= force[2][q];
    tx[j] += torque_j[0][q], ty[j] += torque_j[1][q], tz[j] += torque_j[2][q];
  }
  c.row = row;
}

PairForces::PairView PairForces::view(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                                      double step_dt, VerletList& list) const {
  const Velocities full{now.vx.data(), now.vy.data(), now.vz.data(), now.wx.data(), now.wy.data(), now.wz.data()};
  const Velocities half{g.vx.data(), g.vy.data(), g.vz.data(), g.wx.data(), g.wy.data(), g.wz.data()};
  return {g.x.data(), g.y.data(), g.z.data(), g.diameter.data(), g.fx.data(), g.fy.data(), g.fz.data(),
          g.tx.data(), g.ty.data(), g.tz.data(), half, law.dashpot_half_step ? half : full, packed_.data(),
          list.touching.data(), list.history.data(), box.length, box.width, step_dt, box.periodic_y, margin_,
          g.mobile_count, law};
}

void PairForces::add_forces_serially(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                                     double step_dt, VerletList& list) {
  if (list.generation() != binned_generation_) bin_slabs(g, list, box), binned_generation_ = list.generation();
  const PairView v = view(g, now, box, law, step_dt, list);
  const LawInputs in(v);
  RowSum row;
  // A listed pair through the contact law; a touching one's terms added to both grains, i's summed
  // over its row's pairs first.
  auto handle = [&](std::uint32_t i, std::uint32_t k) {
    const std::uint32_t j = list.partner[k];
    const Contact p = with_readings(law.readings, [&]<LawReadings R>() { return contact<R>(in, i, j, k); });
    list.touching[k] = p.touch, list.history[k] = {Vec3(p.spring.x, p.spring.y, p.spring.z)};
    if (!p.touch) return;
    const Triple torque_i = p.ri * p.turn, torque_j = p.rj * p.turn;
    row.add(i, p.force_i.x, p.force_i.y, p.force_i.z, torque_i.x, torque_i.y, torque_i.z, v.fx, v.fy, v.fz, v.tx, v.ty,
            v.tz);
    v.fx[j] -= p.force_i.x, v.fy[j] -= p.force_i.y, v.fz[j] -= p.force_i.z;
    v.tx[j] += torque_j.x, v.ty[j] += torque_j.y, v.tz[j] += torque_j.z;
  };
  // The rows of slab s's grains, in slab order, with the pairs `keep(slab of j)` takes.
  auto rows_of_slab = [&](int s, auto keep) {
    for (std::uint32_t q = slabs_.first(s); q < slabs_.first(s + 1); ++q)
      for (std::uint32_t i = slabs_.grains()[q], k = list.row_start[i]; k < list.row_start[i + 1]; ++k)
        if (keep(slabs_.slab_of(list.partner[k]))) handle(i, k);
  };
  // Every slab handles its rows' pairs but those it hands down, then those the slab above hands down
  // to it (SlabSchedule::hands_down, the gathering's rule); the even slabs first, then the odd ones
  // (the class comment, SlabSchedule): each grain receives its terms in the threaded path's order.
  for (int colour = 0; colour < 2; ++colour) {
    for (int s = colour; s < slabs_.slabs(); s += 2) {
      const int above = slabs_.above(s);
      const auto self = static_cast<std::uint32_t>(s), up = static_cast<std::uint32_t>(above);
      rows_of_slab(s, [&](std::uint32_t slab_j) { return !slabs_.hands_down(self, slab_j); });
      if (above >= 0) rows_of_slab(above, [&](std::uint32_t slab_j) { return slabs_.hands_down(up, slab_j); });
    }
    row.add_to(v.fx, v.fy, v.fz, v.tx, v.ty, v.tz), row.grain = -1;
  }
}

PairForces::SlabPass PairForces::start_pass(Grains& g, const PredictedVelocities& now, const Channel& box,
                                            const PairLaw& law, double step_dt, VerletList& list, const Plan& plan,
                                            int slot, const SlabSchedule::Bands& bands) {
  if (plan.gather) gather_near_pairs(list, box, slot, bands);
  return SlabPass(*this, candidates_[static_cast<std::size_t>(slot)], view(g, now, box, law, step_dt, list));
}

void PairForces::SlabPass::flush() { evaluate(v_, c_, count_), scatter(v_, c_, count_); }

void PairForces::SlabPass::visit(int slab, int above) {
  auto flush_batch = [this] { flush(); };
  pairs_.screen(v_, pairs_.near_pairs_[static_cast<std::size_t>(slab)].own, c_, count_, flush_batch);
  if (above >= 0) pairs_.screen(v_, pairs_.near_pairs_[static_cast<std::size_t>(above)].down, c_, count_, flush_batch);
}

void PairForces::SlabPass::complete() {
  // The pending terms added, the row's sum too: the next slab's rows are other grains'.
  flush(), count_ = 0;
  c_.row.add_to(v_.fx, v_.fy, v_.fz, v_.tx, v_.ty, v_.tz), c_.row.grain = -1;
}

std::size_t PairForces::near_pair_count() const {
  std::size_t count = 0;
  for (const auto& near : near_pairs_) count += near.own.word.size() + near.down.word.size();
  return count;
}

std::size_t PairForces::contact_count(const VerletList& list) {
  std::size_t count = 0;
  for (auto t : list.touching) count += t;
  return count;
}

}  // namespace flatchute
