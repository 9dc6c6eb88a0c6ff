#pragma once
#include <cmath>
#include <numbers>

#include "core/config.hpp"

namespace flatchute {

//! \brief Run constants of one pair type, derived once from the physical inputs (k_n, e_n, e_t, μ).
//!
//! Paper, Sec. "Simulation method": the damped oscillators of the normal and tangential springs
//! have the same half period t_c, which gives 7 k_t (π² + ln² e_n) = 2 k_n (π² + ln² e_t).
//! The dashpots follow from e = exp(-γ t_c / (2 m)) with the pair's effective mass m (normal)
//! and 2/7 of it (tangential, solid spheres). Both γ scale as sqrt(m_eff); the constants here
//! are the factors in front (docs/model.md gives the formulas and units).
struct PairLaw {
  double k_n;              //!< normal stiffness (mg/D)
  double k_t;              //!< tangential stiffness (mg/D)
  double mu;               //!< Coulomb friction coefficient
  double gamma_n_factor;   //!< γ_n = gamma_n_factor · sqrt(m_eff)   (m sqrt(g/D))
  double gamma_t_factor;   //!< γ_t = gamma_t_factor · sqrt(m_eff)
};

//! \brief The coefficients of one contact: PairLaw evaluated at the pair's effective mass.
struct ContactCoefficients {
  double k_n, k_t, gamma_n, gamma_t, mu;
};

inline PairLaw derive_pair_law(const ContactInputs& in) {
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
  return law;
}

inline ContactCoefficients coefficients(const PairLaw& law, double sqrt_effective_mass) {
  return {law.k_n, law.k_t, law.gamma_n_factor * sqrt_effective_mass, law.gamma_t_factor * sqrt_effective_mass,
          law.mu};
}

//! Duration t_c of a normal collision (time during which δ > 0) for effective mass m_eff.
inline double contact_duration(const ContactInputs& in, double effective_mass) {
  constexpr double pi2 = std::numbers::pi * std::numbers::pi;
  const double ln_en = std::log(in.restitution_normal);
  return std::sqrt(effective_mass * (pi2 + ln_en * ln_en) / in.stiffness_normal);
}

}  // namespace flatchute
