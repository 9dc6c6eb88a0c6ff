#pragma once
#include <cmath>
#include <numbers>

#include "core/contact_inputs.hpp"

namespace flatchute {

//! \brief The readings of the contact law where the paper leaves a choice (ContactModel documents each),
//! as one value the law is compiled for: every evaluation takes its branch of each reading, and
//! computes nothing of the other (with_readings picks the compiled law at run time).
struct LawReadings {
  bool spring_excludes_dashpot = false;       //!< sliding: k_t s = F_t − γ_t v_t instead of F_t
  bool spring_projected = false;              //!< projected after growing, instead of turned keeping its length
  bool damping_proportional_to_mass = false;  //!< γ ∝ m_eff instead of sqrt(m_eff) (LAMMPS)
};

//! Calls `f.template operator()<R>()` with R = `readings`: one compiled law for each combination.
template <class F>
decltype(auto) with_readings(const LawReadings& readings, F&& f) {
  const int k = readings.spring_excludes_dashpot + 2 * readings.spring_projected + 4 * readings.damping_proportional_to_mass;
  switch (k) {
    case 0: return f.template operator()<LawReadings{false, false, false}>();
    case 1: return f.template operator()<LawReadings{true, false, false}>();
    case 2: return f.template operator()<LawReadings{false, true, false}>();
    case 3: return f.template operator()<LawReadings{true, true, false}>();
    case 4: return f.template operator()<LawReadings{false, false, true}>();
    case 5: return f.template operator()<LawReadings{true, false, true}>();
    case 6: return f.template operator()<LawReadings{false, true, true}>();
    default: return f.template operator()<LawReadings{true, true, true}>();
  }
}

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
  double gamma_t_factor;   //!< γ_t = gamma_t_factor · sqrt(m_eff), or · m_eff (readings)
  bool dashpot_half_step = false;  //!< the dashpots see the half-step velocities
  LawReadings readings{};          //!< how the spring is kept and the dashpots scale (ContactModel)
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
  law.readings = {model.spring_excludes_dashpot, model.spring_projected, model.damping_proportional_to_mass};
  if (law.readings.damping_proportional_to_mass) {
    law.gamma_n_factor /= std::sqrt(reference_mass);
    law.gamma_t_factor /= std::sqrt(reference_mass);
  }
  law.dashpot_half_step = model.dashpot_half_step;
  return law;
}

//! The coefficients of a contact whose dashpots scale by `damping_scale` (damping_scale() gives it).
[[gnu::always_inline]] inline ContactCoefficients coefficients(const PairLaw& law, double damping_scale) {
  return {law.k_n, law.k_t, law.gamma_n_factor * damping_scale, law.gamma_t_factor * damping_scale, law.mu};
}
//! sqrt(m_eff), or m_eff with the reading damping_proportional_to_mass (readings known at compile time,
//! as in the pair loop's law, leave one of the two).
[[gnu::always_inline]] inline double damping_scale(double m_eff, const LawReadings& readings) {
  return readings.damping_proportional_to_mass ? m_eff : std::sqrt(m_eff);
}

}  // namespace flatchute
