#pragma once
#include <array>
#include <vector>

#include "average/sphere_weights.hpp"

namespace flatchute {

//! \brief Time sums of the kernel-weighted moments on the (y, z) grid, averaged over x:
//! ⟨Σ k_i⟩, ⟨Σ v_i k_i⟩ and ⟨Σ |v_i|² k_i⟩ (Paper, "Mean velocity and fluctuations").
//! Compute and average are separate: add_grain() accumulates, end_sample() counts one instant, the
//! accessors divide. The one implementation for the run's online averages and the analysis of snapshots.
struct MomentSums {
  GridYZ grid;
  double length;       //!< L, the period along x (D)
  int snapshots = 0;   //!< instants sampled
  std::vector<double> volume;                   //!< Σ V_i,cell (D³)
  std::array<std::vector<double>, 3> momentum;  //!< Σ V v (D³ sqrt(gD))
  std::vector<double> speed2;                   //!< Σ V |v|²

  MomentSums(const GridYZ& g, double length_);
  //! Adds one grain of radius r at (y, z) with velocity v (sqrt(gD)); `weights` is scratch space.
  void add_grain(double y, double z, double r, const double v[3], std::vector<CellWeight>& weights);
  void end_sample() { ++snapshots; }
  void merge(const MomentSums& other);

  //! ν = ⟨Σ V⟩ / (L dy dz) of one cell.
  double packing_fraction(std::size_t c) const;
  //! v̄ = ⟨Σ V v⟩ / ⟨Σ V⟩ (NaN in an empty cell).
  double velocity(std::size_t c, int axis) const;
  //! T = ½ (⟨Σ V |v|²⟩ / ⟨Σ V⟩ − |v̄|²).
  double temperature(std::size_t c) const;
};

}  // namespace flatchute
