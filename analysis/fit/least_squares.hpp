#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace flatchute::analysis {

//! \brief A fit that cannot be made: too few points, degenerate or non-finite data. The message says which.
struct FitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

//! A model y(x; p) with its derivatives ∂y/∂p_k.
struct Model {
  std::function<double(double x, const std::vector<double>& p)> value;
  std::function<void(double x, const std::vector<double>& p, std::vector<double>& gradient)> gradient;
};

struct FitResult {
  std::vector<double> parameters, errors;  //!< best fit and 1σ uncertainties
  double chi2 = 0;                         //!< Σ ((y − model)/σ)² at the optimum
  int dof = 0;                             //!< points − parameters
  double r2 = 0;                           //!< coefficient of determination
  double rms = 0;                          //!< RMS residual (units of y)
};

//! \brief Weighted least squares minimised with NLopt inside bounds: a global search (CRS2 with
//! local mutation, seeded) when `global`, then a local polish (SLSQP with the analytic gradient),
//! started from `start`. Uncertainties from the Jacobian at the optimum (GSL, gsl_multifit_covar),
//! scaled by χ²/dof when the points carry no error bars (`sigma` empty).
FitResult least_squares(const Model& m, const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& sigma, std::vector<double> start, const std::vector<double>& lower,
                        const std::vector<double>& upper, bool global);

//! Throws FitError unless every value is finite and there are more points than `parameters`.
void check_fit_input(const std::string& what, const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& sigma, std::size_t parameters);

}  // namespace flatchute::analysis
