#pragma once
#include <array>
#include <vector>

#include "cg/sphere_weights.hpp"
#include "io/snapshot.hpp"

namespace flatchute::analysis {

//! \brief Time sums of the kernel-weighted moments on the (y, z) grid, averaged over x:
//! ⟨Σ k_i⟩, ⟨Σ v_i k_i⟩ and ⟨Σ |v_i|² k_i⟩ (Paper, "Mean velocity and fluctuations").
//! Compute and average are separate: add() accumulates one snapshot, the accessors divide.
struct MomentSums {
  GridYZ grid;
  double length;       //!< L, the period along x (D)
  int snapshots = 0;
  std::vector<double> volume;                   //!< Σ V_i,cell (D³)
  std::array<std::vector<double>, 3> momentum;  //!< Σ V v (D³ sqrt(gD))
  std::vector<double> speed2;                   //!< Σ V |v|²

  MomentSums(const GridYZ& g, double length_);
  //! Adds the grains of one snapshot whose centre satisfies `select(z)` (all by default).
  void add(const Snapshot& s, double z_below = 1e300);
  void merge(const MomentSums& other);

  //! ν = ⟨Σ V⟩ / (L dy dz) of one cell.
  double packing_fraction(std::size_t c) const;
  //! v̄ = ⟨Σ V v⟩ / ⟨Σ V⟩ (NaN in an empty cell).
  double velocity(std::size_t c, int axis) const;
  //! T = ½ (⟨Σ V |v|²⟩ / ⟨Σ V⟩ − |v̄|²).
  double temperature(std::size_t c) const;
};

}  // namespace flatchute::analysis
