#pragma once
#include <vector>

#include "core/channel.hpp"
#include "core/grains.hpp"
#include "core/team.hpp"
#include "core/vec3.hpp"
#include "neighbor/displacement_range.hpp"

namespace flatchute {

//! \brief The forces and torques of the last evaluation, kept through the next one: with the
//! half-step velocities they give the velocities at the end of the step, which the dashpots see.
//!
//! The dashpots must see the velocity at the time the force acts: with the half-step velocity the
//! restitution coefficients would be off at first order in dt (by about 1 % for the base at dt = 1e-4).
//! The end-of-step velocity is predicted as the half-step one kicked by the last forces over half a
//! step (predicted_velocity). A contact law predicts it for the grains it meets only: a few per cent
//! of the grains touch something at a step in the flowing state, and predictions stored for every
//! grain cost the integration pass six arrays more to write back at every step (the flowing state
//! ran 2–5 % slower, docs/performance.md). The pass starts the next forces in these arrays (the
//! evaluation before last's, no longer needed), and swap_with then exchanges them with the grains'.
struct LastForces {
  std::vector<double> fx, fy, fz, tx, ty, tz;  // mg, mgD
  //! A place per grain, every force zero (as before a first evaluation).
  void resize(std::size_t grains) {
    for (auto* a : {&fx, &fy, &fz, &tx, &ty, &tz}) a->assign(grains, 0.0);
  }
  //! After the pass, by one thread while the others wait: the grains then hold the forces the pass
  //! started (gravity alone), and these the forces it kicked with.
  void swap_with(Grains& g) {
    fx.swap(g.fx), fy.swap(g.fy), fz.swap(g.fz), tx.swap(g.tx), ty.swap(g.ty), tz.swap(g.tz);
  }
};

//! A component of a grain's velocity (angular velocity) at the end of the step, predicted from the
//! half-step one and the last force (torque): `kick` is h/m (h/I), h half the time since the last
//! evaluation. The operations of the integration pass's half kick.
[[gnu::always_inline]] inline double predicted_velocity(double half_step, double last_force, double kick) {
  return half_step + last_force * kick;
}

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
  //! drift and the wrap into the periodic cell; the next forces started in `next` (gravity alone,
  //! no torque), the grains' own left as they are for the dashpots' predictions (LastForces).
  //! Wrapping at every step (not only at list rebuilds) keeps each position a function of the
  //! trajectory alone, so a restart, which rebuilds its list at another moment, stays bit-identical.
  //! Returns the range of the new positions' displacements from `reference`, which the neighbour
  //! list's rebuild test needs: found here, the positions are not read a second time.
  //! Called by every thread of `team`: each advances its block of the grains and returns the range
  //! over these (fixed grains included); the caller combines them, and swaps `next` with the grains'
  //! forces once every thread's pass is done. `next` has a place per grain.
  DisplacementRange advance(Grains& g, const Channel& box, bool close_last, LastForces& next,
                            const ReferencePositions& reference, const Team& team) const;

  //! The start of the very first force evaluation: the forces gravity alone, and no last forces.
  void start_first_evaluation(Grains& g, LastForces& last) const;
};

}  // namespace flatchute
