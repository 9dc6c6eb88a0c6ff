#pragma once
#include <cmath>
#include <numbers>

namespace flatchute {

//! \brief Physical inputs of one pair type (grain–grain or grain–wall), as in the paper's Table I.
struct ContactInputs {
  double stiffness_normal;        //!< k_n (mg/D)
  double restitution_normal;      //!< e_n, in (0, 1]
  double restitution_tangential;  //!< e_t, in (0, 1]
  double friction;                //!< μ (Coulomb), ≥ 0
};

//! \brief The contact law's readings where the paper leaves a choice (docs/model.md, docs/fidelity.md).
//!
//! The defaults are flatchute's; each one switched gives the reading of LAMMPS's
//! `gran/hooke/history` and `wall/gran hooke/history`, so the two codes can be compared choice by choice.
struct ContactModel {
  //! When a contact slides: the spring holds the whole capped force, k_t s = F_t (false), or the capped
  //! force minus the dashpot's part, k_t s = F_t − γ_t v_t (true, LAMMPS).
  bool spring_excludes_dashpot = false;
  //! The spring taken into the tangent plane: turned keeping its length, before it grows by the step's
  //! displacement (false), or projected onto the plane after it grew, shortening it (true, LAMMPS).
  bool spring_projected = false;
  //! The dashpots see the velocity predicted at the time the force acts (false), or the half-step
  //! velocity the grains drift with (true, LAMMPS's velocity Verlet).
  bool dashpot_half_step = false;
  //! γ ∝ sqrt(m_eff), so that every pair restitutes exactly e (false); or γ = γ̂ m_eff with γ̂ fixed
  //! at the pair of two grains of diameter D (a grain of diameter D on a wall), LAMMPS's (true).
  bool damping_proportional_to_mass = false;
};

//! Duration t_c of a normal collision (time during which δ > 0) for effective mass m_eff.
inline double contact_duration(const ContactInputs& in, double effective_mass) {
  constexpr double pi2 = std::numbers::pi * std::numbers::pi;
  const double ln_en = std::log(in.restitution_normal);
  return std::sqrt(effective_mass * (pi2 + ln_en * ln_en) / in.stiffness_normal);
}

}  // namespace flatchute
