#pragma once
#include <cstdint>
#include <vector>

#include "contact/pair_law.hpp"
#include "core/channel.hpp"
#include "core/grains.hpp"
#include "integrate/velocity_verlet.hpp"
#include "neighbor/verlet_list.hpp"

namespace flatchute {

//! \brief What one touching pair does to its first grain i (grain j receives −force).
struct PairContribution {
  double force[3];   //!< force on i (mg)
  double torque[3];  //!< torque per radius (mg): torque on i is r_i·this, on j r_j·this
};

//! \brief The contact force of every touching pair at the last evaluation; pairs of the list that do
//! not touch (VerletList::touching == 0) hold stale values and are skipped by the gather.
struct PairForces {
  std::vector<PairContribution> contribution;

  //! Evaluates the contact law on every pair of the list and updates the pairs' springs.
  //! The springs grow with the grains' (half-step) velocities over `step_dt`; the dashpots use `now`.
  void evaluate(const Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                double step_dt, VerletList& list);
  //! Adds each grain's pair forces to its force and torque, in the order fixed by the list.
  void gather(const VerletList& list, Grains& g) const;
  static std::size_t contact_count(const VerletList& list);
};

}  // namespace flatchute
