#pragma once
#include <cmath>

#include "contact/pair_law.hpp"
#include "core/vec3.hpp"

namespace flatchute {

//! \brief Geometry of one contact between body i (a grain) and body j (a grain or a wall).
struct ContactGeometry {
  Vec3 normal;             //!< unit vector from i's centre towards j (for a wall: into the wall)
  double overlap;          //!< δ = r_i + r_j − distance (> 0 in contact; r_j = 0 for a wall)
  Vec3 contact_velocity;   //!< velocity of i's contact point relative to j's now, for the dashpots (sqrt(gD))
  Vec3 step_displacement;  //!< displacement of i's contact point relative to j's over the last step (D)
};

//! \brief What a contact does to grain i; j receives −force_on_i.
struct ContactForce {
  Vec3 force_on_i;         //!< (mg)
  Vec3 torque_per_radius;  //!< torque on i is r_i · this, on j r_j · this (mg)
};

//! The paper's linear spring–dashpot with tangential history and Coulomb friction.
//!
//! Force on j from i: F_n = (k_n δ + γ_n v_n) n, F_t = k_t s + γ_t v_t, with v_n = v·n the approach
//! velocity, v_t the tangential part of the contact-point velocity and s = ∫ v_t dt the tangential
//! spring. The normal law is left unclamped (it may pull slightly at the end of a collision) so
//! that a binary collision restitutes exactly e_n. Coulomb: if |k_t s + γ_t v_t| > μ|F_n| the
//! contact slides, F_t = μ|F_n| along the trial force and the spring is set on the cone,
//! k_t s = F_t, so that |k_t s| ≤ μ|F_n| always (docs/model.md).
//! Updates only `spring`, which is first turned into the current tangent plane, keeping its length,
//! then grows by the tangential part of the contact points' relative displacement over the step.
inline ContactForce linear_spring_dashpot(const ContactCoefficients& c, const ContactGeometry& g, Vec3& spring) {
  const Vec3& n = g.normal;
  const double v_n = g.contact_velocity.dot(n);
  const Vec3 v_t = g.contact_velocity - v_n * n;
  const double f_n = c.k_n * g.overlap + c.gamma_n * v_n;

  // The contact frame turns as the grains roll; a spring left out of the tangent plane would push along n.
  const double s2 = spring.squaredNorm();
  if (s2 > 0) {
    const Vec3 in_plane = spring - spring.dot(n) * n;
    const double p2 = in_plane.squaredNorm();
    spring = p2 > 0 ? Vec3(in_plane * std::sqrt(s2 / p2)) : Vec3::Zero();
  }
  spring += g.step_displacement - g.step_displacement.dot(n) * n;

  Vec3 f_t = c.k_t * spring + c.gamma_t * v_t;
  const double limit = c.mu * std::abs(f_n);
  const double ft2 = f_t.squaredNorm();
  if (ft2 > limit * limit) {
    f_t *= limit / std::sqrt(ft2);
    spring = f_t / c.k_t;
  }
  const Vec3 on_j = f_n * n + f_t;
  return {-on_j, -n.cross(f_t)};
}

}  // namespace flatchute
