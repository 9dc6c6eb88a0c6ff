#pragma once
#include <atomic>
#include <cstdint>
#include <vector>

#include "contact/pair_law.hpp"
#include "core/channel.hpp"
#include "core/grains.hpp"
#include "core/predicted_velocities.hpp"
#include "core/team.hpp"
#include "neighbor/near_set.hpp"
#include "neighbor/verlet_list.hpp"

namespace flatchute {

//! \brief Adds every touching pair's force and torque to both grains, in parallel, in an order that
//! depends on the state alone.
//!
//! At each build of the list the grains are binned, by their positions then, into slabs along y at
//! least D(1+p) + skin wide. Until the next build no grain moves more than skin/2 across the flow
//! (VerletList::needs_rebuild), so two grains that touch are less than D(1+p) + skin apart in the
//! binned positions: a touching partner is in the grain's slab or a next one. A pair whose j is in the
//! slab below i's is handled by that slab, any other by i's slab: a slab writes to its own grains and
//! those of the slab above only (with a periodic y the first slab is above the last), so slabs two
//! apart never write to the same grain. Even slabs run first, in parallel, then odd ones; an odd slab
//! waits only for the even slabs beside it (no barrier between the colours: of these, only the one above
//! a band's top odd slab is another thread's, the next band's first, which that thread does first). A slab
//! handles first the pairs of its own grains' rows (the grains in index order, each row in its
//! order), then the pairs of the rows of the slab above whose partner is in it (in the same order).
//! Each grain therefore receives its contributions in an order fixed by the state and the list's
//! builds, whatever the thread count. (With slabs twice as wide,
//! each pair handled by i's slab, the threads' bands moved by 1/12 of a colour at a time on the
//! paper's channel, too coarse to follow two cores of unequal speeds: docs/performance.md.)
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
  //! Room for `grains` grains and `threads` threads (outside a parallel region, before one).
  void reserve(std::size_t grains, int threads);

  // A force evaluation, called by every thread of `team`: pack_positions, then (after the threads'
  // drifts are combined) plan, then add_forces.

  //! Packs the positions of this thread's grains (the blocks of VelocityVerlet::advance). The grains
  //! have drifted with their (half-step) velocities over `step_dt` since the last evaluation:
  //! returns the range of that drift over this thread's grains.
  DisplacementRange pack_positions(const Grains& g, double step_dt, const Team& team);
  //! What the evaluation will do, from the drift of all grains: the same on every thread, since
  //! no thread writes the bookkeeping it reads until add_forces has passed its first barrier.
  struct Plan {
    bool bin;             //!< bin the slabs again (the list was built again)
    bool gather;          //!< gather the near pairs again
    double closing;       //!< the near set's closing after this evaluation (D)
  };
  Plan plan(const DisplacementRange& drift, const VerletList& list) const;
  //! Evaluates the contact law on every pair that may touch and adds the forces; the springs grow with the
  //! grains' (half-step) velocities over `step_dt`, the dashpots use `now`. Returns once this thread's
  //! forces are added: the caller waits for the other threads' before it reads or writes any force,
  //! and calls end_evaluation in that wait.
  void add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law, double step_dt,
                  VerletList& list, const Plan& plan, const Team& team);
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
    ++evaluation_;
  }
  static std::size_t contact_count(const VerletList& list);
  //! Gatherings of the near pairs so far (for --profile).
  std::int64_t near_gatherings() const { return near_gatherings_; }
  //! How many near pairs the last gathering kept.
  std::size_t near_pair_count() const;
  //! Slabs of colour 0 (even) or 1 (odd). The threads share out the even ones (Team::slab_block), and
  //! a thread's band of slabs runs from its first even slab to the next thread's.
  std::size_t slabs_of_colour(int colour) const { return static_cast<std::size_t>((slabs_ - colour + 1) / 2); }
  //! How many mobile grains were binned below slab `s` at the last binning (0 before the first).
  std::size_t mobile_grains_before_slab(std::size_t s) const {
    return mobile_before_.empty() ? 0 : mobile_before_[std::min(s, mobile_before_.size() - 1)];
  }
  //! Reorders the packed positions with the grains (Grains::permute), between a pass and the list
  //! build that follows (the build bins the slabs again).
  void permute(const std::vector<std::uint32_t>& new_to_old) { reorder(packed_, new_to_old); }
  //! Whether the grains have been binned into slabs yet.
  bool binned() const { return !mobile_before_.empty(); }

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
  //! Bins the grains by the positions the list was built at.
  void bin_slabs(const Grains& g, const VerletList& list, const Channel& box);
  //! The near pairs of the slabs of this thread's band, from the packed positions (every thread of
  //! the team).
  void gather_near_pairs(const VerletList& list, const Channel& box, const Team& team);
  //! This thread's slabs of one colour: begin, begin + 2, … before end.
  struct SlabSteps {
    int begin, end;
  };
  SlabSteps band_slabs(const Team& team, int colour) const {
    const Team::Block band = team.slab_block(slabs_of_colour(0));
    return {colour + 2 * static_cast<int>(band.begin), std::min(colour + 2 * static_cast<int>(band.end), slabs_)};
  }
  int slabs_ = 1;
  std::uint64_t binned_generation_ = 0;  //!< the list build the slabs belong to
  float margin_ = 0;  //!< screen_margin of the last build's positions (D)
  std::vector<std::uint32_t> slab_start_, slab_grains_, slab_of_, slab_fill_;
  std::vector<std::size_t> mobile_before_;  //!< mobile grains binned below each slab (slabs_ + 1)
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
  //! Per even slab, the last evaluation in which it was the first of a band and had added its terms:
  //! the only even slabs another thread waits for (a cache line each: the thread that raises one and
  //! the thread that waits for it are different).
  struct alignas(64) EvenSlabDone {
    std::atomic<std::uint64_t> evaluation{0};
  };
  std::vector<EvenSlabDone> even_done_;
  std::uint64_t evaluation_ = 1;  //!< the current evaluation (from 1)
  //! A thread's room for all the listed pairs of one slab, where the gathering writes every pair
  //! (no branch) and keeps the near ones, and for those of them it hands down: the slabs' own lists
  //! then take only what they keep.
  std::vector<SlabNearPairs> gather_room_;
  //! The slab next to slab s on the side of larger y (−1: none; with a periodic y the first one is
  //! above the last).
  int slab_above(int s) const { return s + 1 < slabs_ ? s + 1 : (periodic_slabs_ ? 0 : -1); }
  //! The slab next to slab s on the side of smaller y (−1: none).
  int slab_below(int s) const { return s > 0 ? s - 1 : (periodic_slabs_ ? slabs_ - 1 : -1); }
  bool periodic_slabs_ = false;  //!< the slabs wrap around (periodic y, at least two of them)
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
  struct PairView;  //!< the grains' arrays and the evaluation's scalars as one thread's own (pair_forces.cpp)
  struct LawInputs;  //!< what the contact law reads of a PairView (pair_forces.cpp)
  PairView view(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law, double step_dt,
                VerletList& list) const;
  struct Contact;    //!< one pair's contact, what contact() returns (pair_forces.cpp)
  static Contact contact(const LawInputs& in, std::int64_t i, std::int64_t j, std::int64_t k);
  //! Screens `pairs` (the near pairs of a slab's rows), appending those that may touch to `c` after its
  //! first `count`; a full batch goes to `flush` (evaluate and scatter) first.
  template <class Flush>
  void screen(const PairView& v, const NearPairs& pairs, Candidates& c, std::size_t& count, Flush&& flush) const;
  //! The contact law on the first `count` pairs of `c`, in vector lanes: writes `c` only.
  static void evaluate(const PairView& v, Candidates& c, std::size_t count);
  //! Their springs written back and their forces added to the grains, in the order they passed.
  static void scatter(const PairView& v, Candidates& c, std::size_t count);
  //! The schedule of an evaluation on this thread: `visit(s, above)` for each slab s of its band, the
  //! even ones, then the odd ones, each after the slab above it if that is another thread's; after
  //! the band's first even slab and after each colour, `complete()` (its terms must be added then),
  //! and the first even slab announced done to the thread below.
  template <class Visit, class Complete>
  void for_each_slab(const Team& team, WorkTimer& work, Visit&& visit, Complete&& complete);
};

}  // namespace flatchute
