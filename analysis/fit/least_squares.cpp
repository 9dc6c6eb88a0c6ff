#include "fit/least_squares.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlin.h>
#include <nlopt.hpp>

namespace flatchute::analysis {
namespace {

struct Problem {
  const Model* model;
  const std::vector<double> *x, *y, *sigma;
  std::vector<double> g;
};

double objective(unsigned n, const double* p, double* grad, void* data) {
  auto& pr = *static_cast<Problem*>(data);
  std::vector<double> params(p, p + n);
  if (grad) std::fill(grad, grad + n, 0.0);
  double sum = 0;
  for (std::size_t i = 0; i < pr.x->size(); ++i) {
    const double w = pr.sigma->empty() ? 1.0 : 1.0 / (*pr.sigma)[i];
    const double r = ((*pr.y)[i] - pr.model->value((*pr.x)[i], params)) * w;
    sum += r * r;
    if (grad) {
      pr.model->gradient((*pr.x)[i], params, pr.g);
      for (unsigned k = 0; k < n; ++k) grad[k] += -2 * r * w * pr.g[k];
    }
  }
  return std::isfinite(sum) ? sum : 1e300;
}

}  // namespace

void check_fit_input(const std::string& what, const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& sigma, std::size_t parameters) {
  if (x.size() != y.size() || (!sigma.empty() && sigma.size() != x.size()))
    throw FitError(fmt::format("{}: {} x values, {} y values and {} errors do not match", what, x.size(), y.size(), sigma.size()));
  if (x.size() <= parameters)
    throw FitError(fmt::format("{}: {} points cannot determine {} parameters (more points than parameters are needed)",
                               what, x.size(), parameters));
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw FitError(fmt::format("{}: point {} is not finite (x = {}, y = {})", what, i, x[i], y[i]));
    if (!sigma.empty() && !(sigma[i] > 0 && std::isfinite(sigma[i])))
      throw FitError(fmt::format("{}: point {} has error bar {}; error bars must be finite and > 0", what, i, sigma[i]));
  }
  if (std::all_of(x.begin(), x.end(), [&](double v) { return v == x.front(); }))
    throw FitError(fmt::format("{}: every point has the same x = {}; the curve is undetermined", what, x.front()));
}

namespace {
//! Minimises the χ² of `pr` from `start` (replaced by the minimum) within the bounds: a seeded global
//! search first when `global`, then a local polish. Returns the least χ².
double minimise(Problem& pr, std::vector<double>& start, const std::vector<double>& lower,
                const std::vector<double>& upper, bool global) {
  const unsigned n = static_cast<unsigned>(start.size());
  double best = 0;
  if (global) {
    nlopt::opt g(nlopt::GN_CRS2_LM, n);
    nlopt::srand(12345);  // the global search is seeded: the same data give the same fit
    g.set_lower_bounds(lower);
    g.set_upper_bounds(upper);
    g.set_min_objective(objective, &pr);
    g.set_maxeval(20000);
    g.set_xtol_rel(1e-8);
    try {
      g.optimize(start, best);
    } catch (const nlopt::roundoff_limited&) {
    }
  }
  nlopt::opt local(nlopt::LD_SLSQP, n);
  local.set_lower_bounds(lower);
  local.set_upper_bounds(upper);
  local.set_min_objective(objective, &pr);
  local.set_xtol_rel(1e-12);
  local.set_ftol_rel(1e-14);
  local.set_maxeval(5000);
  try {
    local.optimize(start, best);
  } catch (const nlopt::roundoff_limited&) {
  }
  return best;
}

//! The parameters' errors (from the covariance of the weighted Jacobian at the fit, scaled by χ²/dof
//! when the points have no error bars), R² and the rms residual of the fit `r`.
void add_errors_and_quality(const Model& m, const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& sigma, std::vector<double>& g, FitResult& r) {
  const std::size_t n = r.parameters.size();
  gsl_matrix* J = gsl_matrix_alloc(x.size(), n);
  gsl_matrix* cov = gsl_matrix_alloc(n, n);
  double ss_res = 0, ss_tot = 0, mean = 0;
  for (double v : y) mean += v / y.size();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = sigma.empty() ? 1.0 : 1.0 / sigma[i];
    m.gradient(x[i], r.parameters, g);
    for (std::size_t k = 0; k < n; ++k) gsl_matrix_set(J, i, k, g[k] * w);
    const double res = y[i] - m.value(x[i], r.parameters);
    ss_res += res * res;
    ss_tot += (y[i] - mean) * (y[i] - mean);
  }
  gsl_multifit_covar(J, 1e-12, cov);
  const double scale = sigma.empty() && r.dof > 0 ? r.chi2 / r.dof : 1.0;
  for (std::size_t k = 0; k < n; ++k) r.errors.push_back(std::sqrt(gsl_matrix_get(cov, k, k) * scale));
  gsl_matrix_free(J);
  gsl_matrix_free(cov);
  r.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : std::nan("");
  r.rms = std::sqrt(ss_res / x.size());
}
}  // namespace

FitResult least_squares(const Model& m, const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& sigma, std::vector<double> start, const std::vector<double>& lower,
                        const std::vector<double>& upper, bool global) {
  Problem pr{&m, &x, &y, &sigma, std::vector<double>(start.size())};
  FitResult r;
  r.chi2 = minimise(pr, start, lower, upper, global);
  r.parameters = start;
  r.dof = static_cast<int>(x.size()) - static_cast<int>(start.size());
  add_errors_and_quality(m, x, y, sigma, pr.g, r);
  return r;
}

}  // namespace flatchute::analysis
