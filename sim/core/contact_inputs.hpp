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

//! Duration t_c of a normal collision (time during which δ > 0) for effective mass m_eff.
inline double contact_duration(const ContactInputs& in, double effective_mass) {
  constexpr double pi2 = std::numbers::pi * std::numbers::pi;
  const double ln_en = std::log(in.restitution_normal);
  return std::sqrt(effective_mass * (pi2 + ln_en * ln_en) / in.stiffness_normal);
}

}  // namespace flatchute
