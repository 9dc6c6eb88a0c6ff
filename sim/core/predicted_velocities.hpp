#pragma once
#include <cstdint>
#include <vector>

#include "core/grains.hpp"

namespace flatchute {

//! \brief Velocities at the end of the step, predicted from the half-step ones and the last forces.
//!
//! The dashpots must see the velocity at the time the force acts: with the half-step velocity the
//! restitution coefficients would be off at first order in dt (by about 1 % for the base at dt = 1e-4).
struct PredictedVelocities {
  std::vector<double> vx, vy, vz, wx, wy, wz;
  void resize(std::size_t grains) {
    for (auto* a : {&vx, &vy, &vz, &wx, &wy, &wz}) a->resize(grains);
  }
  //! Reorders them with the grains (Grains::permute).
  void permute(const std::vector<std::uint32_t>& new_to_old) {
    for (auto* a : {&vx, &vy, &vz, &wx, &wy, &wz}) reorder(*a, new_to_old);
  }
};

}  // namespace flatchute
