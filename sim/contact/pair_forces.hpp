#pragma once
#include <cstdint>
#include <vector>

#include "contact/pair_law.hpp"
#include "core/channel.hpp"
#include "core/grains.hpp"
#include "integrate/velocity_verlet.hpp"
#include "neighbor/verlet_list.hpp"

namespace flatchute {

//! \brief Adds every touching pair's force and torque to both grains, in parallel, in an order that
//! depends on the state alone.
//!
//! At each build of the list the grains are binned, by their positions then, into slabs along y at
//! least 2 (D(1+p) + skin) wide. Until the next build no grain moves more than skin/2 across the flow
//! (VerletList::needs_rebuild), so two grains
//! that touch are less than D(1+p) + skin apart in the binned positions: a touching partner is at
//! most one slab away, and no grain can touch partners on both sides of its slab. Slabs two apart
//! therefore never write to the same grain. Even slabs run first, in parallel, then odd ones; inside
//! a slab the grains go in index order and each pair (i, j) is handled once, by i's slab, in the
//! order of i's row. Each grain therefore receives its contributions in an order fixed by the state
//! and the list's builds, whatever the thread count.
class PairForces {
 public:
  //! Evaluates the contact law on every listed pair and adds the forces; the springs grow with the
  //! grains' (half-step) velocities over `step_dt`, the dashpots use `now`.
  void add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law, double step_dt,
                  VerletList& list);
  static std::size_t contact_count(const VerletList& list);

 private:
  //! Positions and radius in single precision, packed in 16 bytes: the screen of the listed pairs
  //! (most of which do not touch) reads one aligned block per partner.
  struct alignas(16) PackedGrain {
    float x, y, z, r;
  };
  //! Added to the screen's reach (D): far above the single-precision rounding of positions < 10^3 D.
  static constexpr float screen_margin = 1e-3f;
  void pack_positions(const Grains& g);
  //! Bins the grains by the positions the list was built at.
  void bin_slabs(const Grains& g, const VerletList& list, const Channel& box);
  int slabs_ = 1;
  std::uint64_t binned_generation_ = 0;  //!< the list build the slabs belong to
  std::vector<std::uint32_t> slab_start_, slab_grains_, slab_of_, slab_fill_;
  std::vector<PackedGrain> packed_;
  //! A thread's pairs that passed the screen, and their contacts (structure of arrays). Every array
  //! holds 64-bit elements: the vectoriser sizes its lanes by the narrowest type in the loop, and
  //! bytes or 32-bit indices would make it handle 16 or 32 contacts at once, with most values spilled.
  struct Candidates {
    std::vector<std::uint64_t> passed;  //!< (i << 32 | k) of each pair that passed the screen
    std::vector<std::int64_t> i, j, k, touch;
    std::vector<double> force[3], torque_i[3], torque_j[3], spring[3];
    std::size_t capacity() const { return i.size(); }
    void reserve(std::size_t n) {
      passed.resize(n), i.resize(n), j.resize(n), k.resize(n), touch.resize(n);
      for (int a = 0; a < 3; ++a) force[a].resize(n), torque_i[a].resize(n), torque_j[a].resize(n), spring[a].resize(n);
    }
  };
  std::vector<Candidates> candidates_;
};

}  // namespace flatchute
