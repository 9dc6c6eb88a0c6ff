#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "core/channel.hpp"
#include "core/grains.hpp"
#include "core/vec3.hpp"
#include "neighbor/displacement_range.hpp"

namespace flatchute {

//! \brief Half Verlet list built from a cell list, with the contact history of each pair stored alongside:
//! its tangential spring and whether it touched at the last force evaluation.
//!
//! Pairs (i, j) with i < j and distance < r_i + r_j + skin. Row i lists its partners by their gap
//! at the build (distance − r_i − r_j), in `gap_classes` classes of skin/gap_classes each, and by
//! ascending j inside a class: a pair whose gap was g can touch only once the grains' displacements
//! since the build allow the separation to shrink by g, so until then the classes beyond that are
//! skipped (screened_end). The order is fixed by the positions at the build alone.
class VerletList {
 public:
  static constexpr int gap_classes = 4;
  std::vector<std::uint32_t> row_start;  //!< pairs of grain i: [row_start[i], row_start[i+1])
  std::vector<std::uint32_t> partner;    //!< j of each pair
  //! End of gap class c < gap_classes − 1 of row i, relative to its start: class_end[(gap_classes − 1) i + c]
  std::vector<std::uint16_t> class_end;
  std::vector<Vec3> spring;             //!< tangential spring s of each pair (D)
  std::vector<std::uint8_t> touching;   //!< 1 if the pair was in contact at the last evaluation

  //! Rebuilds the pairs, keeping the history of every pair that stays listed. After the grains have
  //! been reordered, `previous_index[i]` is the index grain i had when the list was last built.
  void build(const Grains& g, const Channel& box, double skin,
             const std::vector<std::uint32_t>* previous_index = nullptr);
  //! True once two grains may have come closer by more than the skin since the last build: some grain
  //! has moved more than half the skin relative to the flow's mean displacement along x. Updates
  //! closing_bound().
  bool needs_rebuild(const Grains& g, const Channel& box);
  //! The same from the displacements since the build, found by the caller's own pass over the grains.
  bool needs_rebuild(const DisplacementRange& moved);
  //! The most any listed pair's separation can have shrunk since the build, over every position
  //! needs_rebuild has seen since (D).
  double closing_bound() const { return closing_bound_; }
  //! Gap classes of every row that may hold touching pairs now: those whose gap at the build is
  //! below closing_bound() (with a margin for rounding). Pairs past them cannot touch.
  int screened_classes() const;
  //! End of the pairs of row i that screened_classes() covers.
  std::uint32_t screened_end(std::uint32_t i, int classes) const {
    return classes == gap_classes ? row_start[i + 1]
                                  : row_start[i] + class_end[(gap_classes - 1) * static_cast<std::size_t>(i) + classes - 1];
  }
  std::size_t pair_count() const { return partner.size(); }
  double skin() const { return skin_; }
  //! The positions the list was last built at (D): the next build comes once a grain is skin/2 away.
  const std::vector<double>& reference_x() const { return x_ref_; }
  const std::vector<double>& reference_y() const { return y_ref_; }
  const std::vector<double>& reference_z() const { return z_ref_; }
  //! Counts the builds: a change tells a user of the list that the reference positions moved.
  std::uint64_t generation() const { return generation_; }
  //! Index of pair (i, j), i < j, or -1 when it is not listed (a search along row i).
  std::int64_t find(std::uint32_t i, std::uint32_t j) const;

 private:
  std::vector<double> x_ref_, y_ref_, z_ref_;
  double skin_ = 0, closing_bound_ = 0;
  std::uint64_t generation_ = 0;
  // Reused between builds so that a rebuild allocates nothing in steady state.
  std::vector<std::uint32_t> cell_of_, cell_start_, cell_grains_, new_row_start_, new_partner_;
  std::vector<std::uint16_t> new_class_end_;
  std::vector<std::vector<std::uint32_t>> thread_rows_;
  std::vector<Vec3> new_spring_;
  std::vector<std::uint8_t> new_touching_;
};

//! Every pair within r_i + r_j + skin by an O(N²) search: the reference the cell-list build is tested against.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Grains& g, const Channel& box, double skin);

}  // namespace flatchute
