#pragma once
#include <array>
#include <vector>

#include "contact/pair_law.hpp"
#include "core/channel.hpp"
#include "core/grains.hpp"
#include "core/vec3.hpp"
#include "integrate/velocity_verlet.hpp"

namespace flatchute {

//! The flat frictional planes: the base z = 0 and the side walls y = 0 ("left") and y = W ("right").
enum WallId { base_wall = 0, left_wall = 1, right_wall = 2 };
constexpr int wall_count = 3;

//! \brief Contact state of every grain with every flat wall.
//!
//! A wall is a body of infinite mass, zero velocity and zero radius: it goes through the same
//! contact law as a grain pair (Paper: "This whole approach is repeated for grain-wall
//! interactions with a different set of parameters"), with its own tangential spring per grain.
struct FlatWalls {
  bool side_walls = true;
  std::array<std::vector<Vec3>, wall_count> spring;         //!< tangential spring per grain (D)
  std::array<std::vector<Vec3>, wall_count> force_on_wall;  //!< force of grain i on the wall at the last evaluation (mg)
  std::array<std::vector<std::uint8_t>, wall_count> touching;  //!< 1 if grain i touched the wall then

  void resize(std::size_t grains);
  //! Adds the wall forces and torques to the mobile grains' force arrays and records force_on_wall.
  //! Springs grow with the half-step velocities over `step_dt`; the dashpots use `now`.
  void add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law, double step_dt);
  std::size_t contact_count(const Grains& g) const;
  //! Grains screened per block before their contacts are computed.
  static constexpr long screen_block = 256;
  //! Follows a reordering of the grains (Grains::permute).
  void permute(const std::vector<std::uint32_t>& new_to_old);
};

}  // namespace flatchute
