#pragma once
#include <vector>

#include "core/channel.hpp"
#include "core/grains.hpp"
#include "core/vec3.hpp"

namespace flatchute {

//! Velocity-Verlet half kick of grain i: v += (F/m) h, ω += (q/I) h.
inline void kick(Grains& g, long i, double h) {
  const double a = h / g.mass[i], b = h / g.inertia[i];
  g.vx[i] += g.fx[i] * a, g.vy[i] += g.fy[i] * a, g.vz[i] += g.fz[i] * a;
  g.wx[i] += g.tx[i] * b, g.wy[i] += g.ty[i] * b, g.wz[i] += g.tz[i] * b;
}

//! The half kick of every mobile grain.
inline void half_kick(Grains& g, double h) {
  const long n = static_cast<long>(g.mobile_count);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) kick(g, i, h);
}

//! Velocity-Verlet half kick then drift x += v dt, and the wrap into the periodic cell, in one pass
//! (the same operations as half_kick followed by a drift, grain by grain).
//! Wrapping at every step (not only at list rebuilds) keeps each position a function of the
//! trajectory alone, so a restart, which rebuilds its list at another moment, stays bit-identical.
inline void kick_and_drift(Grains& g, const Channel& box, double h, double dt) {
  const long n = static_cast<long>(g.mobile_count);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    kick(g, i, h);
    g.x[i] += g.vx[i] * dt, g.y[i] += g.vy[i] * dt, g.z[i] += g.vz[i] * dt;
    if (g.x[i] >= box.length) g.x[i] -= box.length, ++g.image_x[i];
    else if (g.x[i] < 0) g.x[i] += box.length, --g.image_x[i];
    if (box.periodic_y) {
      if (g.y[i] >= box.width) g.y[i] -= box.width, ++g.image_y[i];
      else if (g.y[i] < 0) g.y[i] += box.width, --g.image_y[i];
    }
  }
}

//! \brief Velocities at the end of the step, predicted from the half-step ones and the last forces.
//!
//! The dashpots must see the velocity at the time the force acts: with the half-step velocity the
//! restitution coefficients would be off at first order in dt (by about 1 % for the base at dt = 1e-4).
struct PredictedVelocities {
  std::vector<double> vx, vy, vz, wx, wy, wz;

  //! v + h F/m, ω + h q/I for the mobile grains; zero for the fixed grains of a bumpy base. In the
  //! same pass, starts the next force evaluation: F = m g (0 on fixed grains), torque 0.
  void predict_and_start_forces(Grains& g, double h, const Vec3& gravity) {
    for (auto* a : {&vx, &vy, &vz, &wx, &wy, &wz}) a->resize(g.size());
    const long n = static_cast<long>(g.size()), mobile = static_cast<long>(g.mobile_count);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      const double a = i < mobile ? h / g.mass[i] : 0.0, b = i < mobile ? h / g.inertia[i] : 0.0;
      const double keep = i < mobile ? 1.0 : 0.0;
      vx[i] = keep * g.vx[i] + g.fx[i] * a, vy[i] = keep * g.vy[i] + g.fy[i] * a, vz[i] = keep * g.vz[i] + g.fz[i] * a;
      wx[i] = keep * g.wx[i] + g.tx[i] * b, wy[i] = keep * g.wy[i] + g.ty[i] * b, wz[i] = keep * g.wz[i] + g.tz[i] * b;
      const double m = i < mobile ? g.mass[i] : 0.0;  // fixed base grains collect only the grains' forces
      g.fx[i] = m * gravity.x(), g.fy[i] = m * gravity.y(), g.fz[i] = m * gravity.z();
      g.tx[i] = g.ty[i] = g.tz[i] = 0.0;
    }
  }
};

}  // namespace flatchute
