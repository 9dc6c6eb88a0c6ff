#pragma once
#include <cstdint>
#include <array>
#include <vector>

#include "average/moment_sums.hpp"
#include "core/walls.hpp"

namespace flatchute {

//! \brief Everything a stretch of a run adds up to (a block of the time average, or a whole window):
//! the moment sums of all grains and of the basal layer (centres below `basal_height`), and the
//! forces of the grains on the walls summed over the steps.
struct WindowSums {
  MomentSums all, basal;
  double basal_height;
  std::array<std::vector<double>, wall_count> wall_normal, wall_tangential;  //!< Σ force × steps per bin, 3 components (mg)
  std::int64_t wall_steps = 0;
  double wall_bin_width = 0;

  WindowSums(const GridYZ& grid, double length, double basal_height_);
  //! One grain of one sampled instant (radius r at (y, z), velocity v in sqrt(gD)).
  void add_grain(double y, double z, double r, const double v[3]);
  //! Closes the instant whose grains were added.
  void end_sample() { all.end_sample(), basal.end_sample(); }
  //! Adds wall forces per bin (N_bins × 3 each, mg) that hold `steps` steps: summed over them
  //! (scale 1), or their mean (scale = steps).
  void add_walls(const std::array<std::vector<double>, wall_count>& normal,
                 const std::array<std::vector<double>, wall_count>& tangential, std::int64_t steps, double scale,
                 double bin_width);
  void merge(const WindowSums& o);
  //! Mean force of the grains on wall w, bin b, component a (mg).
  double wall_mean(bool normal, int w, std::size_t b, int a) const;
  std::size_t wall_bins(int w) const { return wall_normal[w].size() / 3; }

 private:
  std::vector<CellWeight> weights_;
};

}  // namespace flatchute
