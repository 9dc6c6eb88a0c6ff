#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "core/channel.hpp"
#include "core/grains.hpp"

namespace flatchute {

//! \brief Half Verlet list built from a cell list, with the tangential spring of each pair stored alongside.
//!
//! Pairs (i, j) with i < j and distance < r_i + r_j + skin; row i lists its partners j in
//! ascending order, and the transposed index lists, for each grain, the pairs where it is the
//! second member, in ascending i. Force sums therefore run in an order fixed by the grain
//! indices alone, whatever the thread count and whenever the list was rebuilt.
class VerletList {
 public:
  std::vector<std::uint32_t> row_start;  //!< pairs of grain i: [row_start[i], row_start[i+1])
  std::vector<std::uint32_t> partner;    //!< j of each pair
  std::vector<double> spring_x, spring_y, spring_z;  //!< tangential spring s of each pair (D)
  std::vector<std::uint32_t> col_start;  //!< pairs where grain j is second: col_pair[col_start[j] .. col_start[j+1])
  std::vector<std::uint32_t> col_pair;

  //! Rebuilds the pairs, keeping the spring of every pair that stays listed.
  void build(const Grains& g, const Channel& box, double skin);
  //! True once some mobile grain has moved more than half the skin since the last build.
  bool needs_rebuild(const Grains& g, const Channel& box) const;
  std::size_t pair_count() const { return partner.size(); }
  std::uint32_t first_of(std::uint32_t pair) const;  //!< i of a pair (binary search of row_start)
  //! Index of pair (i, j), i < j, or -1 when it is not listed.
  std::int64_t find(std::uint32_t i, std::uint32_t j) const;

 private:
  std::vector<double> x_ref_, y_ref_, z_ref_;
  double skin_ = 0;
  // Reused between builds so that a rebuild allocates nothing in steady state.
  std::vector<std::uint32_t> cell_of_, cell_start_, cell_grains_, new_row_start_, new_partner_;
  std::vector<double> new_sx_, new_sy_, new_sz_;
};

//! Every pair within r_i + r_j + skin by an O(N²) search: the reference the cell-list build is tested against.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Grains& g, const Channel& box, double skin);

}  // namespace flatchute
