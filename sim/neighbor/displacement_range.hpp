#pragma once
#include <algorithm>
#include <limits>

namespace flatchute {

//! \brief How far the grains have moved since some moment (a Verlet list's build, the last step):
//! the range of their displacements along the flow (x) and the largest displacement across it
//! (y, z), squared (D, D²).
//!
//! Found by whichever pass already visits every grain (the integration pass) and handed to
//! VerletList::needs_rebuild and PairForces. Minima and maxima are exact in any order: the same
//! whatever the thread count.
struct DisplacementRange {
  double lowest_x = std::numeric_limits<double>::infinity();
  double highest_x = -std::numeric_limits<double>::infinity();
  double across2 = 0;

  //! The range over the grains of both.
  DisplacementRange joined(const DisplacementRange& o) const {
    return {std::min(lowest_x, o.lowest_x), std::max(highest_x, o.highest_x), std::max(across2, o.across2)};
  }
  //! Grains that have not moved (the fixed grains of a bumpy base) belong to the range too.
  void include_resting() { lowest_x = std::min(lowest_x, 0.0), highest_x = std::max(highest_x, 0.0); }
  //! The largest displacement relative to a common shift s along the flow, squared (D²). A pair's
  //! separation changes by at most |(d_i − s) − (d_j − s)| whatever s; with s at the middle of the
  //! range along x, that is at most twice the square root of this (0 when no grain is in the range).
  double drift2() const {
    if (!(lowest_x <= highest_x)) return 0;
    const double half_range = 0.5 * (highest_x - lowest_x);
    return half_range * half_range + across2;
  }
};

//! The positions the displacements are measured from, one per grain (D).
struct ReferencePositions {
  const double *x, *y, *z;
};

}  // namespace flatchute
