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

//! \brief Three Cartesian components as plain doubles: what the contact law computes with.
//!
//! The pair loop evaluates the law for several contacts at once in vector lanes; whole-object copies
//! of Eigen vectors (returned values, aggregate members) stop GCC's vectoriser, plain structs do not.
struct Triple {
  double x, y, z;
};
inline Triple operator+(const Triple& a, const Triple& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Triple operator-(const Triple& a, const Triple& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Triple operator-(const Triple& a) { return {-a.x, -a.y, -a.z}; }
inline Triple operator*(double s, const Triple& a) { return {s * a.x, s * a.y, s * a.z}; }
inline Triple operator/(const Triple& a, double s) { return {a.x / s, a.y / s, a.z / s}; }
inline double dot(const Triple& a, const Triple& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Triple cross(const Triple& a, const Triple& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
//! `pick ? a : b` component by component (a select of whole structs would be a copy through a pointer).
inline Triple select(bool pick, const Triple& a, const Triple& b) {
  return {pick ? a.x : b.x, pick ? a.y : b.y, pick ? a.z : b.z};
}
inline Triple triple(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 vec3(const Triple& t) { return Vec3(t.x, t.y, t.z); }

//! What a contact does to grain i, in plain components (see ContactForce).
struct ContactPush {
  Triple force_on_i, torque_per_radius;
};

//! The paper's linear spring–dashpot with tangential history and Coulomb friction.
//!
//! Force on j from i: F_n = (k_n δ + γ_n v_n) n, F_t = k_t s + γ_t v_t, with v_n = v·n the approach
//! velocity, v_t the tangential part of the contact-point velocity and s = ∫ v_t dt the tangential
//! spring. The normal law is left unclamped (it may pull slightly at the end of a collision) so
//! that a binary collision restitutes exactly e_n. Coulomb: if |k_t s + γ_t v_t| > μ|F_n| the
//! contact slides, F_t = μ|F_n| along the trial force and the spring is set back: by default on the
//! cone, k_t s = F_t, so that |k_t s| ≤ μ|F_n| always (the paper's "|s| ≤ |F_t|/k_t"); with
//! `spring_excludes_dashpot`, k_t s = F_t − γ_t v_t (LAMMPS).
//! Updates only `spring`, which is taken into the current tangent plane (by default turned keeping its
//! length, then grown by the tangential part of the contact points' relative displacement over the
//! step; with `spring_projected`, grown, then projected) (docs/model.md). Arguments as in ContactGeometry.
// Always inlined, and written with selects instead of branches, so that a loop over contacts
// vectorises (every lane does the scalar operations: the bytes are those of a scalar evaluation); the
// readings R are fixed at compile time, so that a lane computes its reading's branch only.
template <LawReadings R>
[[gnu::always_inline]] inline ContactPush linear_spring_dashpot(const ContactCoefficients& c, const Triple& n,
                                                                double overlap, const Triple& contact_velocity,
                                                                const Triple& step_displacement, Triple& spring) {
  const double v_n = dot(contact_velocity, n);
  const Triple v_t = contact_velocity - v_n * n;
  const double f_n = c.k_n * overlap + c.gamma_n * v_n;

  // The contact frame turns as the grains roll; a spring left out of the tangent plane would push along n.
  const Triple growth = step_displacement - dot(step_displacement, n) * n;
  if constexpr (R.spring_projected) {
    const Triple grown = spring + growth;
    spring = grown - dot(grown, n) * n;
  } else {
    const double s2 = dot(spring, spring);
    const Triple in_plane = spring - dot(spring, n) * n;
    const double p2 = dot(in_plane, in_plane);
    const double keep = std::sqrt(s2 / p2);
    spring = select(s2 > 0, select(p2 > 0, keep * in_plane, Triple{0, 0, 0}), spring) + growth;
  }

  const Triple dashpot = c.gamma_t * v_t;
  const Triple trial = c.k_t * spring + dashpot;
  const double limit = c.mu * std::abs(f_n);
  const double ft2 = dot(trial, trial);
  const bool slides = ft2 > limit * limit;
  const Triple f_t = select(slides, (limit / std::sqrt(ft2)) * trial, trial);
  if constexpr (R.spring_excludes_dashpot)
    spring = select(slides, (f_t - dashpot) / c.k_t, spring);
  else
    spring = select(slides, f_t / c.k_t, spring);
  const Triple on_j = f_n * n + f_t;
  return {-on_j, -cross(n, f_t)};
}

//! The same law on Eigen vectors, with its readings chosen at run time (walls, tests).
inline ContactForce linear_spring_dashpot(const ContactCoefficients& c, const ContactGeometry& g, Vec3& spring,
                                          const LawReadings& readings = {}) {
  Triple s = triple(spring);
  const ContactPush p = with_readings(readings, [&]<LawReadings R>() {
    return linear_spring_dashpot<R>(c, triple(g.normal), g.overlap, triple(g.contact_velocity),
                                    triple(g.step_displacement), s);
  });
  spring = vec3(s);
  return {vec3(p.force_on_i), vec3(p.torque_per_radius)};
}

}  // namespace flatchute
