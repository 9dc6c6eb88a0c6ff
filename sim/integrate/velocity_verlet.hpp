#pragma once
#include <vector>

#include "core/channel.hpp"
#include "core/grains.hpp"
#include "core/predicted_velocities.hpp"
#include "core/index_range.hpp"
#include "core/vec3.hpp"
#include "neighbor/displacement_range.hpp"

namespace flatchute {

//! \brief The grain passes of velocity Verlet.
//!
//! A step is: half kick with the last forces, drift, new forces, half kick with the new forces. The
//! closing half kick of one step and the opening one of the next use the same forces, so they are
//! done in one pass over the grains (`advance`), and done alone (`close_step`) only when someone
//! looks at the velocities between two steps. Both paths perform the same floating-point operations
//! in the same order, v = (v + F h/m) + F h/m, so the trajectory is the same bytes whichever is
//! taken, and however often the run is observed.
struct VelocityVerlet {
  double dt;       //!< time step, sqrt(D/g)
  Vec3 gravity;    //!< g in the channel frame

  //! The closing half kick of every mobile grain: the velocities of the grains become those at the
  //! end of the step (when the forces were last evaluated).
  void close_step(Grains& g) const;

  //! One pass over the grains, then ready for the next force evaluation: the closing half kick of the
  //! last step when `close_last` (i.e. when close_step was not called), the opening half kick, the
  //! drift and the wrap into the periodic cell; the end-of-step velocities predicted for the
  //! dashpots; the forces reset to gravity alone and the torques to zero.
  //! Wrapping at every step (not only at list rebuilds) keeps each position a function of the
  //! trajectory alone, so a restart, which rebuilds its list at another moment, stays bit-identical.
  //! Returns the range of the new positions' displacements from `reference`, which the neighbour
  //! list's rebuild test needs: found here, the positions are not read a second time.
  //! Advances the grains of `share` (a thread's, or all of them) and returns the range over these
  //! (fixed grains included); a schedule of several threads combines theirs. `predicted` has a place
  //! per grain.
  DisplacementRange advance(Grains& g, const Channel& box, bool close_last, PredictedVelocities& predicted,
                            const ReferencePositions& reference, const GrainShare& share) const;

  //! The start of the very first force evaluation: predicted velocities are the current ones, the
  //! forces gravity alone.
  void start_first_evaluation(Grains& g, PredictedVelocities& predicted) const;
};

}  // namespace flatchute
