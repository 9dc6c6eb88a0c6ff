#pragma once
#include <string>
#include <vector>

#include "fit/least_squares.hpp"

namespace flatchute::analysis {

//! \brief Jop et al.'s law μ(I) = μ_s + (μ₂ − μ_s) / (1 + I₀/I), fitted on one branch.
struct MuIFit {
  double mu_s, mu_s_error, mu_2, mu_2_error, i_0, i_0_error;
  double chi2;
  int dof;
};

double mu_of_i(double inertial_number, double mu_s, double mu_2, double i_0);

//! Bounded least squares (global CRS2 search, then a local polish) in 0 < I₀ ≤ 100; weighted by the
//! error bars `mu_error` when given. `start` = (μ_s, μ₂, I₀) only seeds the search.
MuIFit fit_mu_i(const std::vector<double>& inertial_number, const std::vector<double>& mu,
                const std::vector<double>& mu_error, std::vector<double> start = {0.2, 0.6, 0.3}, bool global = true);

//! \brief ν̄ = a + b ⟨I⟩ on one branch (GSL linear least squares, weighted when errors are given).
struct LinearFit {
  double intercept, intercept_error, slope, slope_error;
};
LinearFit fit_linear(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& y_error);

}  // namespace flatchute::analysis
