#pragma once
#include <cstdint>
#include <vector>

#include "contact/pair_law.hpp"
#include "core/channel.hpp"
#include "core/grains.hpp"
#include "integrate/velocity_verlet.hpp"
#include "neighbor/verlet_list.hpp"

namespace flatchute {

//! \brief The contact force of every listed pair at the last evaluation (zero for pairs not in contact).
struct PairForces {
  std::vector<double> fx, fy, fz;  //!< force on the first grain i (mg)
  std::vector<double> cx, cy, cz;  //!< torque per radius (mg): torque on i is r_i·c, on j r_j·c
  std::vector<std::uint8_t> touching;

  //! Evaluates the contact law on every pair of the list and updates the pairs' springs.
  //! The springs grow with the grains' (half-step) velocities over `step_dt`; the dashpots use `now`.
  void evaluate(const Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                double step_dt, VerletList& list);
  //! Adds each grain's pair forces to its force and torque, in the order fixed by the list.
  void gather(const VerletList& list, Grains& g) const;
  std::size_t contact_count() const;
};

}  // namespace flatchute
