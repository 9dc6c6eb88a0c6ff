#pragma once
#include <cstddef>
#include <vector>

#include "core/channel.hpp"

namespace flatchute::analysis {

//! \brief Which neighbours count and when a grain is crystal-like (ten Wolde, Ruiz-Montero & Frenkel,
//! J. Chem. Phys. 104, 9932 (1996), with l = 6): docs/analysis.md, "Local order".
struct BondOrderCriteria {
  //! Neighbours: grains closer than cutoff × (r_i + r_j), between the first shell of a packing at
  //! contact (1) and its second (√2 in a close packing), below the first minimum of a random pack's g(r).
  double cutoff = 1.25;
  double coherence = 0.7;  //!< a bond is solid-like when its q6 coherence d6(i, j) exceeds this
  int solid_bonds = 7;     //!< a grain is crystal-like with at least this many solid-like bonds
};

//! \brief Steinhardt's l = 6 local order of each grain of one configuration.
struct BondOrder {
  std::vector<int> neighbours;        //!< N_b(i)
  std::vector<double> q6;             //!< |q6(i)| (1 / sqrt(N_b) for random bonds, 0.575 in fcc, 0.485 in hcp)
  std::vector<int> solid_bonds;       //!< bonds with d6 > coherence
  std::vector<char> crystal_like;     //!< solid_bonds ≥ the criteria's
};

//! The local order of grains at `position` (N × 3, row-major, D) with diameters `diameter` (D) in
//! `box` (periodic along x, and along y when the box says so). Uses the addition theorem: with
//! S(i, j) = Σ_a Σ_b P6(û_ia · û_jb) over the bonds of i and of j, q6(i) = sqrt(S(i, i)) / N_b(i) and
//! d6(i, j) = S(i, j) / sqrt(S(i, i) S(j, j)), so no spherical harmonic is evaluated.
BondOrder bond_order(const std::vector<double>& position, const std::vector<double>& diameter, const Channel& box,
                     const BondOrderCriteria& criteria = {});

//! The Legendre polynomial P6.
inline double legendre_p6(double x) {
  const double x2 = x * x;
  return (((231 * x2 - 315) * x2 + 105) * x2 - 5) / 16;
}

}  // namespace flatchute::analysis
