#pragma once
#include <cmath>
#include <vector>

#include "fit/least_squares.hpp"

namespace flatchute::analysis {

//! \brief Paper, "Mean velocity and fluctuations": above the rolling layer the bulk follows a Bagnold
//! profile in the frame sliding at V_s: V'_x = A (H'^{3/2} − (H' − z')^{3/2}), with V'_x = (V_x − V_s)/sqrt(gD),
//! z' = (z − z0)/D, H' = (H_p − z0)/D. A and V_s are both fitted, over z0 ≤ z ≤ H_p.
struct BagnoldFit {
  double A, A_error;
  double sliding_velocity, sliding_velocity_error;  //!< fitted V_s (sqrt(gD))
  double h_prime;
  double r2, rms;
  int points;
};

//! The profile's shape H'^{3/2} − (H' − z')^{3/2} (0 for z' ≤ 0, H'^{3/2} above H').
double bagnold_shape(double z_prime, double h_prime);

BagnoldFit fit_bagnold(const std::vector<double>& z, const std::vector<double>& vx, double hydrostatic_height, double z0);

//! A_pred = (2/3) ⟨I⟩ sqrt(ν̄ cos θ) (Paper, "Viscoplastic rheology").
inline double bagnold_prediction(double mean_inertial_number, double packing_fraction, double cos_theta) {
  return 2.0 / 3.0 * mean_inertial_number * std::sqrt(packing_fraction * cos_theta);
}

}  // namespace flatchute::analysis
