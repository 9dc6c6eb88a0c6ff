#pragma once
#include <cmath>
#include <numbers>

#include "core/config.hpp"

namespace flatchute {

//! \brief How the tangential spring is kept: a compile-time choice, so that the contact loop carries
//! no branch for the readings it does not use (ContactModel documents both).
struct TangentialRules {
  bool spring_excludes_dashpot = false;  //!< sliding: k_t s = F_t − γ_t v_t instead of F_t
  bool spring_projected = false;         //!< projected after growing, instead of turned keeping its length
};

//! \brief Run constants of one pair type, derived once from the physical inputs (k_n, e_n, e_t, μ).
//!
//! Paper, Sec. "Simulation method": the damped oscillators of the normal and tangential springs
//! have the same half period t_c, which gives 7 k_t (π² + ln² e_n) = 2 k_n (π² + ln² e_t).
//! The dashpots follow from e = exp(-γ t_c / (2 m)) with the pair's effective mass m (normal)
//! and 2/7 of it (tangential, solid spheres). Both γ scale as sqrt(m_eff); the constants here
//! are the factors in front (docs/model.md gives the formulas and units). With
//! ContactModel::damping_proportional_to_mass (LAMMPS's reading) they scale as m_eff instead, with the
//! factors fixed so that the reference pair restitutes e exactly.
struct PairLaw {
  double k_n;              //!< normal stiffness (mg/D)
  double k_t;              //!< tangential stiffness (mg/D)
  double mu;               //!< Coulomb friction coefficient
  double gamma_n_factor;   //!< γ_n = gamma_n_factor · sqrt(m_eff)   (m sqrt(g/D))
  double gamma_t_factor;   //!< γ_t = gamma_t_factor · sqrt(m_eff)
  bool damping_proportional_to_mass = false;  //!< then γ = factor · m_eff (the factors in sqrt(g/D))
  bool dashpot_half_step = false;             //!< the dashpots see the half-step velocities
  TangentialRules rules{};                    //!< how the spring is kept (ContactModel)
};

//! \brief The coefficients of one contact: PairLaw evaluated at the pair's effective mass.
struct ContactCoefficients {
  double k_n, k_t, gamma_n, gamma_t, mu;
};

//! `reference_mass`: the effective mass at which the dashpots restitute e exactly when they are
//! proportional to m_eff (1/2 for two grains of diameter D, 1 for such a grain on a wall).
inline PairLaw derive_pair_law(const ContactInputs& in, const ContactModel& model = {}, double reference_mass = 1) {
  constexpr double pi2 = std::numbers::pi * std::numbers::pi;
  const double ln_en = std::log(in.restitution_normal), ln_et = std::log(in.restitution_tangential);
  const double kn = in.stiffness_normal;
  PairLaw law;
  law.k_n = kn;
  law.k_t = 2 * kn * (pi2 + ln_et * ln_et) / (7 * (pi2 + ln_en * ln_en));
  law.mu = in.friction;
  const double root = std::sqrt(kn / (pi2 + ln_en * ln_en));  // = m/t_c per sqrt(m): sqrt(m) / t_c · sqrt(m)
  law.gamma_n_factor = 2 * (-ln_en) * root;
  law.gamma_t_factor = (4.0 / 7.0) * (-ln_et) * root;
  law.damping_proportional_to_mass = model.damping_proportional_to_mass;
  if (law.damping_proportional_to_mass) {
    law.gamma_n_factor /= std::sqrt(reference_mass);
    law.gamma_t_factor /= std::sqrt(reference_mass);
  }
  law.dashpot_half_step = model.dashpot_half_step;
  law.rules = {model.spring_excludes_dashpot, model.spring_projected};
  return law;
}

//! The coefficients of a contact of effective mass m_eff (both it and its square root are given: the
//! caller has the root already).
[[gnu::always_inline]] inline ContactCoefficients coefficients(const PairLaw& law, double effective_mass,
                                                                double sqrt_effective_mass) {
  const double scale = law.damping_proportional_to_mass ? effective_mass : sqrt_effective_mass;
  return {law.k_n, law.k_t, law.gamma_n_factor * scale, law.gamma_t_factor * scale, law.mu};
}

//! Duration t_c of a normal collision (time during which δ > 0) for effective mass m_eff.
inline double contact_duration(const ContactInputs& in, double effective_mass) {
  constexpr double pi2 = std::numbers::pi * std::numbers::pi;
  const double ln_en = std::log(in.restitution_normal);
  return std::sqrt(effective_mass * (pi2 + ln_en * ln_en) / in.stiffness_normal);
}

}  // namespace flatchute
