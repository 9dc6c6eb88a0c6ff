#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "walls/flat_walls.hpp"

namespace flatchute {

//! \brief The forces the grains exert on the base and the side walls, summed over the steps of an
//! output interval and binned: in z on the side walls (contact height = the grain's centre), in y
//! on the base (bumpy base: forces on its fixed grains, binned by their y, plus the plane's).
//! The analysis needs them (wall friction μ_W(z), base pressure P_B(y)) and they cannot be
//! rebuilt from positions. Recorded at every step (Simulation::advance).
struct WallForceProfile {
  double bin_width = 0.25;
  std::size_t side_bins = 0, base_bins = 0;
  //! Per wall (WallId), per bin, 3 components (mg), summed over `steps` steps:
  //! the part along the wall's normal and the tangential rest.
  std::array<std::vector<double>, wall_count> normal, tangential;
  std::int64_t steps = 0;

  WallForceProfile() = default;
  WallForceProfile(double width, double bin_width, double side_height);
  //! Adds the forces of the walls' last evaluation (FlatWalls::for_each_contact).
  void record(const FlatWalls& walls);
  //! Adds another profile of the same binning (its steps follow this one's).
  void add(const WallForceProfile& other);
  void reset();
  std::size_t bins(int wall) const { return wall == base_wall ? base_bins : side_bins; }
};

}  // namespace flatchute
