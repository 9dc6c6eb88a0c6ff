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
//! The grains are binned every step into slabs along y at least 2 D(1+p) wide: a touching partner is
//! then at most one slab away, so slabs two apart never write to the same grain. Even slabs run
//! first, in parallel, then odd ones; inside a slab the grains go in index order and each pair (i, j)
//! is handled once, by i's slab. Each grain therefore receives its contributions in a fixed order,
//! whatever the thread count, and pairs that do not touch add nothing, so neither does the moment
//! the list was rebuilt.
class PairForces {
 public:
  //! Evaluates the contact law on every listed pair and adds the forces; the springs grow with the
  //! grains' (half-step) velocities over `step_dt`, the dashpots use `now`.
  void add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law, double step_dt,
                  VerletList& list);
  static std::size_t contact_count(const VerletList& list);

 private:
  void bin_slabs(const Grains& g, const Channel& box);
  int slabs_ = 1;
  std::vector<std::uint32_t> slab_start_, slab_grains_, slab_of_, slab_fill_;
};

}  // namespace flatchute
