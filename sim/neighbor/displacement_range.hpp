#pragma once
#include <algorithm>
#include <limits>

namespace flatchute {

//! \brief How far the grains have moved since a Verlet list was built: the range of their
//! displacements along the flow (x) and the largest displacement across it (y, z), squared (D, D²).
//!
//! Found by whichever pass already visits every grain (the integration pass) and handed to
//! VerletList::needs_rebuild. Minima and maxima are exact in any order: the same whatever the
//! thread count.
struct DisplacementRange {
  double lowest_x = std::numeric_limits<double>::infinity();
  double highest_x = -std::numeric_limits<double>::infinity();
  double across2 = 0;

  //! Grains that have not moved (the fixed grains of a bumpy base) belong to the range too.
  void include_resting() { lowest_x = std::min(lowest_x, 0.0), highest_x = std::max(highest_x, 0.0); }
};

//! The positions the displacements are measured from, one per grain (D).
struct ReferencePositions {
  const double *x, *y, *z;
};

}  // namespace flatchute
