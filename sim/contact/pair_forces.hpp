#pragma once
#include <cstdint>
#include <vector>

#include "contact/pair_law.hpp"
#include "core/channel.hpp"
#include "core/grains.hpp"
#include "core/index_range.hpp"
#include "core/predicted_velocities.hpp"
#include "neighbor/near_set.hpp"
#include "neighbor/verlet_list.hpp"
#include "schedule/slab_schedule.hpp"

namespace flatchute {

//! Raw pointers to one set of grain velocities and angular velocities (the pair forces' loops).
struct GrainVelocities {
  const double *vx, *vy, *vz, *wx, *wy, *wz;
};

//! \brief Adds every touching pair's force and torque to both grains, in parallel, in an order that
//! depends on the state alone.
//!
//! The pairs are summed slab by slab (SlabSchedule: which slab handles a pair, and the order of the
//! slabs on the threads). A slab handles first the pairs of its own grains' rows (the grains in
//! index order, each row in its order), then the pairs of the rows of the slab above whose partner is
//! in it (in the same order). Each grain therefore receives its contributions in an order fixed by the
//! state and the list's builds, whatever the thread count. (With slabs twice as wide, each pair
//! handled by i's slab, the threads' bands moved by 1/12 of a colour at a time on the paper's channel,
//! too coarse to follow two cores of unequal speeds: docs/performance.md.)
//!
//! Most listed pairs are far from touching, so the screen visits only the near pairs: those closer
//! than r_i + r_j + near_skin (+ rounding margins) when they were last gathered, or touching then. The
//! near pairs are gathered again at every list build and whenever the steps since have brought some
//! pair closer by more than near_skin (the sum of the steps' displacement bounds): until then a pair
//! left out can neither touch nor pass the screen, so the pairs that pass, and the bytes, are the
//! same as with a screen of the whole list, whatever near_skin (0 gathers them at every step).
class PairForces {
 public:
  //! `near_skin` (D, ≥ 0): how much closer than touching a pair may be and still be left out.
  explicit PairForces(double near_skin) : near_{near_skin} {}
  //! Room for `grains` grains and `slots` threads (outside a parallel region, before one).
  void reserve(std::size_t grains, int slots);

  // A force evaluation, by each thread of a schedule (integrate/simulation.cpp): pack_positions, then
  // (after the threads' drifts are combined) plan; bin_slabs by one thread if the plan says so; then
  // each thread's SlabPass (start_pass), visited slab by slab in the SlabSchedule's order.

  //! Packs the positions of the grains of `share` (a thread's: the blocks of VelocityVerlet::advance).
  //! The grains have drifted with their (half-step) velocities over `step_dt` since the last
  //! evaluation: returns the range of that drift over these grains.
  DisplacementRange pack_positions(const Grains& g, double step_dt, const GrainShare& share);
  //! What the evaluation will do, from the drift of all grains: the same on every thread, since
  //! no thread writes the bookkeeping it reads until add_forces has passed its first barrier.
  struct Plan {
    bool bin;             //!< bin the slabs again (the list was built again)
    bool gather;          //!< gather the near pairs again
    double closing;       //!< the near set's closing after this evaluation (D)
  };
  Plan plan(const DisplacementRange& drift, const VerletList& list) const;
  //! Bins the grains into the slabs by the positions the list was built at, and sizes what follows
  //! them (one thread, while the others wait, when the plan says `bin`).
  void bin_slabs(const Grains& g, const VerletList& list, const Channel& box);

  class SlabPass;
  //! One thread's part of an evaluation, as slot `slot` with the slabs of `bands`: the near pairs of
  //! its band gathered again first when the plan says so (no wait after: its even slabs' screen reads
  //! the lists of its own band only). The pass evaluates the contact law on every pair of a slab
  //! that may touch and adds the forces; the springs grow with the grains' (half-step) velocities
  //! over `step_dt`, the dashpots use `now`. Once its slabs are visited, the caller waits for the
  //! other threads' before it reads or writes any force, and calls end_evaluation in that wait.
  SlabPass start_pass(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                      double step_dt, VerletList& list, const Plan& plan, int slot, const SlabSchedule::Bands& bands);
  //! The same forces, bytes included, by the plain serial path: one thread, every listed pair through
  //! the contact law in double precision (no screen, no near pairs, no batches), each slab's pairs
  //! in the order the threads' schedule gives them. For checking the threaded path (a test, and
  //! flatchute-sim --serial-reference), and as its readable statement.
  void add_forces_serially(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                           double step_dt, VerletList& list);
  //! The bookkeeping the next plan reads, by one thread while the others wait after add_forces.
  void end_evaluation(const Plan& plan, const VerletList& list) {
    near_.follow({plan.gather, plan.closing}), binned_generation_ = list.generation();
    near_gatherings_ += plan.gather;
    slabs_.end_evaluation();
  }
  static std::size_t contact_count(const VerletList& list);
  //! Gatherings of the near pairs so far (for --profile).
  std::int64_t near_gatherings() const { return near_gatherings_; }
  //! How many near pairs the last gathering kept.
  std::size_t near_pair_count() const;
  //! The slabs and their schedule (the threads' bands follow them: Simulation::follow_slabs).
  const SlabSchedule& slabs() const { return slabs_; }
  //! Reorders the packed positions with the grains (Grains::permute), between a pass and the list
  //! build that follows (the build bins the slabs again).
  void permute(const std::vector<std::uint32_t>& new_to_old) { reorder(packed_, new_to_old); }

  //! Positions and radius in single precision, packed in 16 bytes: the screen of the listed pairs
  //! (most of which do not touch) reads one aligned block per partner.
  struct alignas(16) PackedGrain {
    float x, y, z, r;
  };
  //! Squared separation of two packed grains, by the nearest image (D²).
  [[gnu::always_inline]] static float separation2(const PackedGrain& a, const PackedGrain& b, float length,
                                                   float width, bool periodic_y) {
    float sx = b.x - a.x, sy = b.y - a.y;
    const float sz = b.z - a.z;
    sx = sx > 0.5f * length ? sx - length : (sx < -0.5f * length ? sx + length : sx);
    if (periodic_y) sy = sy > 0.5f * width ? sy - width : (sy < -0.5f * width ? sy + width : sy);
    return sx * sx + sy * sy + sz * sz;
  }
  //! What the screen adds to r_i + r_j (D): twice the most by which single-precision rounding can
  //! lengthen the separation of two grains of `box` whose heights are within `skin` of `reference_z`
  //! (the positions of a list build, until the next one), so that no touching pair fails the screen.
  //! A pair within it of touching costs a pass through the contact law, which finds it apart: with a
  //! fixed 10⁻³ D these were most of the pairs that passed in the flowing state (docs/performance.md).
  static float screen_margin(const Channel& box, const std::vector<double>& reference_z, double skin);

 private:
  //! Pairs screened between two checks of the candidate buffers' room.
  static constexpr std::size_t screen_chunk = 1024;
  //! Room for the pairs that pass, in pairs: a chunk's worth would send each slab's few (a few tens
  //! on the paper's flowing channel, at 0.08 contacts a grain) through the contact law alone, and
  //! the vectorised loop's ends cost at every batch; with two, a batch holds many slabs' pairs.
  static constexpr std::size_t candidate_room = 2 * screen_chunk;
  //! The near pairs of the slabs of `bands`, from the packed positions, with slot `slot`'s room.
  void gather_near_pairs(const VerletList& list, const Channel& box, int slot, const SlabSchedule::Bands& bands);
  SlabSchedule slabs_;
  std::uint64_t binned_generation_ = 0;  //!< the list build the slabs belong to
  float margin_ = 0;  //!< screen_margin of the last build's positions (D)
  NearSet near_;  //!< when to gather the near pairs again
  std::int64_t near_gatherings_ = 0;
  //! Near pairs in the order of a slab's grains and of their rows: (i << 32 | k) of each, and j (a
  //! copy of the list's partner: the screen reads it in order, not through k).
  struct NearPairs {
    std::vector<std::uint64_t> word;
    std::vector<std::uint32_t> j;
  };
  //! The near pairs of one slab's rows: those whose partner is in the slab or the one above, which the
  //! slab handles, and those whose partner is in the slab below, which that one handles.
  struct alignas(64) SlabNearPairs {
    NearPairs own, down;
  };
  std::vector<SlabNearPairs> near_pairs_;
  //! A thread's room for all the listed pairs of one slab, where the gathering writes every pair
  //! (no branch) and keeps the near ones, and for those of them it hands down: the slabs' own lists
  //! then take only what they keep.
  std::vector<SlabNearPairs> gather_room_;
  std::vector<PackedGrain> packed_;
  //! The force and torque a grain receives from its own row's touching pairs, summed so far.
  struct RowSum {
    std::int64_t grain = -1;  //!< −1: none yet
    double force[3], torque[3];
    void add_to(double* fx, double* fy, double* fz, double* tx, double* ty, double* tz) const {
      if (grain < 0) return;
      fx[grain] += force[0], fy[grain] += force[1], fz[grain] += force[2];
      tx[grain] += torque[0], ty[grain] += torque[1], tz[grain] += torque[2];
    }
    //! One touching pair's terms on grain i: summed into the row while it is i's; a new row first adds
    //! the last one's sum to its grain (the arrays), then starts from these terms.
    void add(std::int64_t i, double f0, double f1, double f2, double t0, double t1, double t2, double* fx, double* fy,
             double* fz, double* tx, double* ty, double* tz) {
      if (i != grain) {
        add_to(fx, fy, fz, tx, ty, tz);
        *this = {i, {f0, f1, f2}, {t0, t1, t2}};
      } else {
        force[0] += f0, force[1] += f1, force[2] += f2, torque[0] += t0, torque[1] += t1, torque[2] += t2;
      }
    }
  };
  //! A thread's pairs that passed the screen, and their contacts (structure of arrays). Every array the
  //! contact law's loop reads holds 64-bit elements: the vectoriser sizes its lanes by the narrowest
  //! type in the loop, and bytes or 32-bit indices would make it handle 16 or 32 contacts at once, with
  //! most values spilled.
  struct alignas(64) Candidates {
    RowSum row;  //!< the row being written back, carried from one batch to the next
    std::vector<std::uint64_t> passed;  //!< (i << 32 | k) of each pair that passed the screen
    std::vector<std::uint32_t> passed_j;  //!< and its j
    std::vector<std::int64_t> i, j, k, touch;
    std::vector<double> force[3], torque_i[3], torque_j[3], spring[3];
    std::size_t capacity() const { return i.size(); }
    void reserve(std::size_t n) {
      passed.resize(n), passed_j.resize(n), i.resize(n), j.resize(n), k.resize(n), touch.resize(n);
      for (int a = 0; a < 3; ++a) force[a].resize(n), torque_i[a].resize(n), torque_j[a].resize(n), spring[a].resize(n);
    }
  };
  std::vector<Candidates> candidates_;

  // An evaluation, step by step: screen -> evaluate -> scatter.
  //! The grains' arrays and the evaluation's scalars, as one thread's own. Every function that reads
  //! it copies what it reads into locals: the byte stores to `touching` may alias anything reached
  //! through a pointer, and a value reloaded at every pair costs the loop.
  struct PairView {
    const double *x, *y, *z, *d;
    double *fx, *fy, *fz, *tx, *ty, *tz;
    GrainVelocities half, dashpot;  //!< the springs grow with the half-step velocities; the dashpots see `dashpot`
    const PackedGrain* packed;
    std::uint8_t* touching;
    ContactHistory* history;  //!< the list's: the paper's law keeps a spring (D)
    double length, width, dt;
    bool periodic_y;
    float margin;
    std::size_t mobile;  //!< grains from here on are fixed (infinite mass)
    PairLaw law;
  };
  struct LawInputs;  //!< what the contact law reads of a PairView (pair_forces.cpp)
  PairView view(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law, double step_dt,
                VerletList& list) const;
  struct Contact;    //!< one pair's contact, what contact() returns (pair_forces.cpp)
  template <LawReadings R>
  static Contact contact(const LawInputs& in, std::int64_t i, std::int64_t j, std::int64_t k);
  //! Screens `pairs` (the near pairs of a slab's rows), appending those that may touch to `c` after its
  //! first `count`; a full batch goes to `flush` (evaluate and scatter) first.
  template <class Flush>
  void screen(const PairView& v, const NearPairs& pairs, Candidates& c, std::size_t& count, Flush&& flush) const;
  //! The contact law on the first `count` pairs of `c`, in vector lanes: writes `c` only. The law is
  //! compiled for each combination of its readings (evaluate_as), and the run's is picked once a batch.
  static void evaluate(const PairView& v, Candidates& c, std::size_t count);
  template <LawReadings R>
  static void evaluate_as(const PairView& v, Candidates& c, std::size_t count);
  //! Their springs written back and their forces added to the grains, in the order they passed.
  static void scatter(const PairView& v, Candidates& c, std::size_t count);
};

//! \brief One thread's part of a pair-force evaluation (PairForces::start_pass), as the schedule sees
//! it: `visit(s, above)` screens, evaluates and scatters slab s's pairs (its own rows' and those of
//! the slab above handed down to it); `complete()` adds the terms still pending, where the schedule
//! must have them added (SlabSchedule::for_each_slab).
class PairForces::SlabPass {
 public:
  void visit(int slab, int above);
  void complete();

 private:
  friend class PairForces;
  SlabPass(const PairForces& pairs, Candidates& c, const PairView& v) : pairs_(pairs), c_(c), v_(v) {}
  void flush();  //!< the batch so far through the contact law and onto the grains
  const PairForces& pairs_;
  Candidates& c_;
  PairView v_;
  std::size_t count_ = 0;  //!< candidates in the batch
};

}  // namespace flatchute