// Fits on synthetic data with known answers.
#include <catch2/catch.hpp>

#include <cmath>

#include "fit/bagnold.hpp"
#include "fit/mu_i.hpp"
#include "fit/sweep.hpp"
#include "unit/synthetic_run.hpp"

using namespace flatchute;
using namespace flatchute::analysis;
using Catch::Matchers::Contains;

namespace {

std::vector<double> heights() {
  std::vector<double> z;
  for (int k = 0; k < 60; ++k) z.push_back(0.125 + 0.25 * k);
  return z;
}

//! A Bagnold profile below H_p, the rolling layer below z0 and a dilute top above.
std::vector<double> bagnold_profile(const std::vector<double>& z, double A, double vs, double h_p, double sigma, int seed) {
  std::vector<double> v;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double base = z[k] < 1.5 ? vs * z[k] / 1.5 : vs + A * bagnold_shape(z[k] - 1.5, h_p - 1.5);
    v.push_back(base + sigma * test::noise(k, seed, 0));
  }
  return v;
}

bool within(double fitted, double error, double truth, double sigmas = 3) { return std::abs(fitted - truth) <= sigmas * error; }

}  // namespace

TEST_CASE("Bagnold fit recovers A, V_s within the reported uncertainty", "[fit]") {
  const auto z = heights();
  for (int seed : {1, 2, 3}) {
    const BagnoldFit f = fit_bagnold(z, bagnold_profile(z, 0.35, 3.0, 9.0, 0.02, seed), 9.0, 1.5);
    INFO("seed " << seed << ": A = " << f.A << " ± " << f.A_error << ", V_s = " << f.sliding_velocity << " ± "
                 << f.sliding_velocity_error);
    CHECK(within(f.A, f.A_error, 0.35));
    CHECK(within(f.sliding_velocity, f.sliding_velocity_error, 3.0));
    CHECK(f.A_error < 0.005);
    CHECK(f.A_error > 0);
    CHECK(f.r2 > 0.99);
    CHECK(f.rms == Approx(0.02 / std::sqrt(3)).epsilon(0.3));  // uniform noise in ±σ: RMS σ/√3
  }
  CHECK(bagnold_prediction(0.3, 0.58, std::cos(0.3)) == Approx(2.0 / 3.0 * 0.3 * std::sqrt(0.58 * std::cos(0.3))));
}

TEST_CASE("mu(I) fits recover the paper's two parameter sets within their uncertainty", "[fit]") {
  struct Case {
    const char* name;
    double mu_s, mu_2, i_0, i_lo, i_hi;
  };
  for (const Case& c : {Case{"convective", 0.0046, 0.479, 0.13, 0.05, 0.6}, Case{"unidirectional", 0.16, 1.02, 2.06, 0.3, 3.0}}) {
    std::vector<double> i, mu, err;
    for (int k = 0; k < 9; ++k) {
      i.push_back(c.i_lo * std::pow(c.i_hi / c.i_lo, k / 8.0));
      err.push_back(0.002);
      mu.push_back(mu_of_i(i.back(), c.mu_s, c.mu_2, c.i_0) + err.back() * test::noise(k, 7, 1));
    }
    for (bool far_start : {false, true}) {
      const MuIFit f = far_start ? fit_mu_i(i, mu, err, {3.0, 15.0, 80.0}) : fit_mu_i(i, mu, err);
      INFO(c.name << (far_start ? " (started far away)" : "") << ": mu_s " << f.mu_s << " ± " << f.mu_s_error << ", mu_2 "
                  << f.mu_2 << " ± " << f.mu_2_error << ", I_0 " << f.i_0 << " ± " << f.i_0_error);
      CHECK(within(f.mu_s, f.mu_s_error, c.mu_s));
      CHECK(within(f.mu_2, f.mu_2_error, c.mu_2));
      CHECK(within(f.i_0, f.i_0_error, c.i_0));
      CHECK(f.chi2 < 3 * f.dof);
      CHECK(f.i_0_error < 0.5 * c.i_0);  // the data do pin the parameters down
      CHECK(f.mu_s_error < 0.05);
    }
  }
}

TEST_CASE("degenerate fit input gives a clear error, not a number", "[fit]") {
  CHECK_THROWS_WITH(fit_mu_i({0.1, 0.2}, {0.3, 0.4}, {}), Contains("2 points cannot determine 3 parameters"));
  CHECK_THROWS_WITH(fit_mu_i({0.2, 0.2, 0.2, 0.2}, {0.3, 0.4, 0.3, 0.35}, {}), Contains("same x"));
  CHECK_THROWS_WITH(fit_mu_i({0.1, 0.2, std::nan(""), 0.4}, {0.3, 0.4, 0.3, 0.35}, {}), Contains("not finite"));
  CHECK_THROWS_WITH(fit_mu_i({0.1, 0.2, 0.3, 0.4}, {0.3, 0.4, 0.3, 0.35}, {0.01, 0, 0.01, 0.01}), Contains("error bar"));
  CHECK_THROWS_WITH(fit_linear({0.1, 0.2}, {0.5, 0.6}, {}), Contains("cannot determine"));
  CHECK_THROWS_WITH(fit_bagnold(heights(), std::vector<double>(60, 1.0), std::nan(""), 1.5), Contains("H_p"));
  CHECK_THROWS_WITH(fit_bagnold({1.0, 2.0}, {1.0, 2.0}, 1.8, 1.5), Contains("cannot determine"));
}

namespace {

//! A (y, z) map whose width average over the flowing cells is `vx(z)`: v_x faster and ν larger in the
//! middle (a mass-weighted average would be faster than vx(z)), and a dilute column (ν below the flow's
//! threshold, v_x wild) at the wall that the average must leave out.
Table map_across(const std::vector<double>& z, const std::vector<double>& vx) {
  std::vector<double> y, zz, nu, v, zero;
  const int ny = 9;
  for (std::size_t k = 0; k < z.size(); ++k)
    for (int j = 0; j < ny; ++j) {
      const double shape = j == 0 ? 0 : std::cos(M_PI * (j - 4.5) / 8.0) - 0.7;  // averages to ≈ 0 over j = 1…8
      y.push_back(j + 0.5), zz.push_back(z[k]);
      nu.push_back(j == 0 ? 0.01 : 0.5 + 0.1 * shape);
      v.push_back(j == 0 ? 1e3 : vx[k] * (1 + 0.3 * shape)), zero.push_back(0);
    }
  // make the flowing cells' mean exactly vx(z): shift each row by its own offset
  for (std::size_t k = 0; k < z.size(); ++k) {
    double mean = 0;
    for (int j = 1; j < ny; ++j) mean += v[k * ny + j] / (ny - 1);
    for (int j = 1; j < ny; ++j) v[k * ny + j] += vx[k] - mean;
  }
  Table t;
  t.add("y", "D", y).add("z", "D", zz).add("packing_fraction", "", nu).add("vx", "sqrt(gD)", v);
  return t;
}

}  // namespace

TEST_CASE("a sweep splits the branches by label and finds the jump", "[fit]") {
  struct Run {
    double angle;
    const char* regime;
    double i, nu;
  };
  const std::vector<Run> runs = {{13, "stopped", 0.01, 0.6},         {14, "unidirectional-layered", 0.40, 0.60},
                                 {15, "unidirectional-layered", 0.55, 0.595}, {16, "unidirectional-layered", 0.70, 0.59},
                                 {17, "unidirectional-layered", 0.90, 0.585}, {18, "oscillating", 0.20, 0.55},
                                 {19, "convective", 0.25, 0.54},      {20, "convective", 0.30, 0.53},
                                 {21, "convective", 0.36, 0.52},      {22, "convective", 0.43, 0.51}};
  std::vector<std::string> dirs;
  const auto root = test::scratch_dir("sweep");
  const auto z = heights();
  for (const auto& r : runs) {
    const int branch = branch_of(r.regime);
    const double mu = branch == 1 ? mu_of_i(r.i, 0.0046, 0.479, 0.13) : mu_of_i(r.i, 0.16, 1.02, 2.06);
    const double h_p = 8.0, cos_t = std::cos(r.angle * M_PI / 180);
    const double A = bagnold_prediction(r.i, r.nu, cos_t);
    Summary s;
    s.add("angle_deg", r.angle, 0, "degree");
    s.add("side_walls", 1, 0, "");
    s.add("bumpy_base", 0, 0, "");
    s.add("regime", 0, 0, "", r.regime);
    s.add("mean_inertial_number", r.i, 0.01, "");
    s.add("effective_friction", mu, 0.002, "");
    s.add("bulk_packing_fraction", r.nu, 0.002, "");
    s.add("hydrostatic_height", h_p, 0.05, "D");
    s.add("sliding_velocity", 2.0, 0.01, "sqrt(gD)");
    const auto d = root / fmt::format("a{}", r.angle);
    std::filesystem::create_directories(d);
    write_summary((d / "summary.csv").string(), s, "");
    write_table((d / "map_yz.csv").string(), map_across(z, bagnold_profile(z, A, 2.0, h_p, 0.0, 0)), "");
    dirs.push_back(d.string());
  }
  const SweepFits f = fit_sweep(dirs);
  const Summary& p = f.parameters;
  CHECK(p.get("unidirectional.points").value == 4);
  CHECK(p.get("convective.points").value == 5);  // 18° (oscillating) goes with the convective branch
  CHECK(p.get("convective.mu_s").value == Approx(0.0046).margin(1e-6));
  CHECK(p.get("unidirectional.I_0").value == Approx(2.06).epsilon(1e-4));
  CHECK(p.get("transition.jump_I").value == Approx(0.20 - 0.90));
  CHECK(p.get("transition.jump_nu").value == Approx(0.55 - 0.585));
  CHECK(p.get("convective.nu_slope").value < 0);
  CHECK(f.bagnold.rows() == 9);  // the stopped run has no profile to fit
  for (double ratio : f.bagnold.column("A_ratio")) CHECK(ratio == Approx(1.0).epsilon(1e-6));
  for (std::size_t k = 0; k < f.collapse.rows(); ++k)
    CHECK(f.collapse.column("v_over_A")[k] == Approx(f.collapse.column("shape")[k]).margin(1e-6));
  // By angle (--convective-from): 17° joins the convective branch, the stopped 13° stays on none.
  const SweepFits g = fit_sweep(dirs, 17.0);
  CHECK(g.parameters.get("unidirectional.points").value == 3);
  CHECK(g.parameters.get("convective.points").value == 6);
  CHECK(g.points.column("branch").front() == -1);
}
