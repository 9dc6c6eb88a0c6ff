#include "fit/mu_i.hpp"

#include <cmath>

#include <gsl/gsl_fit.h>

namespace flatchute::analysis {

double mu_of_i(double i, double mu_s, double mu_2, double i_0) { return mu_s + (mu_2 - mu_s) / (1 + i_0 / i); }

MuIFit fit_mu_i(const std::vector<double>& inertial_number, const std::vector<double>& mu,
                const std::vector<double>& mu_error, std::vector<double> start, bool global) {
  check_fit_input("μ(I) fit", inertial_number, mu, mu_error, 3);
  for (double i : inertial_number)
    if (!(i > 0)) throw FitError("μ(I) fit: every inertial number must be > 0");
  Model m{[](double i, const std::vector<double>& p) { return mu_of_i(i, p[0], p[1], p[2]); },
          [](double i, const std::vector<double>& p, std::vector<double>& g) {
            const double q = 1 / (1 + p[2] / i);  // 1/(1 + I0/I)
            g[0] = 1 - q;
            g[1] = q;
            g[2] = -(p[1] - p[0]) * q * q / i;
          }};
  const FitResult r = least_squares(m, inertial_number, mu, mu_error, std::move(start), {-2.0, -2.0, 1e-6},
                                    {5.0, 20.0, 100.0}, global);
  return {r.parameters[0], r.errors[0], r.parameters[1], r.errors[1], r.parameters[2], r.errors[2], r.chi2, r.dof};
}

LinearFit fit_linear(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& y_error) {
  check_fit_input("linear fit", x, y, y_error, 2);
  double c0, c1, cov00, cov01, cov11, chi2;
  if (y_error.empty()) {
    gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &chi2);
  } else {
    std::vector<double> w;
    for (double e : y_error) w.push_back(1 / (e * e));
    gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &chi2);
  }
  return {c0, std::sqrt(cov00), c1, std::sqrt(cov11)};
}

}  // namespace flatchute::analysis
