#include "fit/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "fit/bagnold.hpp"
#include "fit/mu_i.hpp"
#include "profiles/flow_profiles.hpp"
#include "profiles/smoothing.hpp"

namespace flatchute::analysis {
namespace {

//! v_x(z) as the plain average over the width of the x-averaged field v̄_x(y, z), over the cells that
//! are part of the flow (ν above AnalysisOptions::dense): the profile whose z-derivative is the
//! y-average ⟨∂v_x/∂z⟩ of ⟨γ̇⟩(z), and so of ⟨I⟩ (docs/check.md, "Bagnold's A").
struct WidthAveraged {
  std::vector<double> z, vx;
};

WidthAveraged width_averaged_vx(const Table& map) {
  const double dense = AnalysisOptions{}.dense;
  const auto &z = map.column("z"), &nu = map.column("packing_fraction"), &vx = map.column("vx");
  std::map<double, std::pair<double, int>> rows;  // z → (Σ v_x, cells)
  for (std::size_t k = 0; k < z.size(); ++k) {
    auto& row = rows[z[k]];
    if (nu[k] > dense && std::isfinite(vx[k])) row.first += vx[k], ++row.second;
  }
  WidthAveraged p;
  for (const auto& [height, sum] : rows)
    p.z.push_back(height), p.vx.push_back(sum.second > 0 ? sum.first / sum.second : std::nan(""));
  return p;
}

struct RunPoint {
  std::string dir, regime;
  double angle;
  Summary summary;
  WidthAveraged profile;
  double value(const std::string& q) const { return summary.get(q).value; }
  double error(const std::string& q) const { return summary.get(q).error; }
};

//! Errors of 0 or NaN (a single block) cannot weight a fit: then the fit is unweighted.
std::vector<double> usable_errors(const std::vector<double>& e) {
  for (double v : e)
    if (!(v > 0) || !std::isfinite(v)) return {};
  return e;
}

//! The keys of a run's configuration that a sweep must share (all but the angle, and what only
//! drives the run: seed, durations, outputs, the start, the averaging), from the `# config:` lines of
//! its summary.csv: "table.key" → value.
std::map<std::string, std::string> shared_physics(const std::string& summary_path) {
  std::ifstream in(summary_path);
  std::map<std::string, std::string> keys;
  std::string table;
  for (std::string line; std::getline(in, line);) {
    const std::string tag = "# config: ";
    if (line.rfind(tag, 0) != 0) continue;
    const std::string text = line.substr(tag.size());
    if (text.size() > 2 && text.front() == '[') {
      table = text.substr(1, text.size() - 2);
      continue;
    }
    const auto eq = text.find(" = ");
    if (eq == std::string::npos) continue;
    const std::string key = table + "." + text.substr(0, eq);
    const bool shared = (table == "geometry" && key != "geometry.angle_deg") || table == "grains" ||
                        table.rfind("contact", 0) == 0 || key == "integration.dt";
    if (shared) keys[key] = text.substr(eq + 3);
  }
  return keys;
}

//! A run's whole configuration, seed included, from the `# config:` lines of its summary.csv: a run
//! is deterministic, so two directories with the same one hold the same run (a copy).
std::string run_identity(const std::string& summary_path) {
  std::ifstream in(summary_path);
  std::string identity;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("# config: ", 0) == 0) identity += line + "\n";
  return identity;
}

//! A sweep is fitted over runs that differ in their angle alone, each given once (by path or as a copy).
void refuse_mixed_runs(const std::vector<std::string>& dirs) {
  std::map<std::string, std::string> seen, same_run;
  std::map<std::string, std::string> first;
  for (const auto& d : dirs) {
    const std::string path = std::filesystem::weakly_canonical(d).string();
    if (!seen.emplace(path, d).second)
      throw FitError(fmt::format("the run {} is given twice (as {} and {}): each run counts once", path, seen[path], d));
    const std::string summary = (std::filesystem::path(d) / "summary.csv").string();
    const std::string identity = run_identity(summary);
    if (!identity.empty() && !same_run.emplace(identity, d).second)
      throw FitError(fmt::format("{} and {} are the same run given twice (the same configuration and seed: a copy?): "
                                 "each run counts once", same_run[identity], d));
    const auto keys = shared_physics(summary);
    if (d == dirs.front()) {
      first = keys;
      continue;
    }
    for (const auto& [key, value] : keys)
      if (first.count(key) && first.at(key) != value)
        throw FitError(fmt::format("{} and {} differ in {} ({} and {}): a sweep is fitted over runs that differ in their "
                                   "angle alone; fit them as separate groups", dirs.front(), d, key, first.at(key), value));
  }
}

//! The runs' summaries and z profiles, by increasing angle.
std::vector<RunPoint> read_runs(const std::vector<std::string>& dirs) {
  std::vector<RunPoint> runs;
  for (const auto& d : dirs) {
    RunPoint p;
    p.dir = d;
    p.summary = read_summary((std::filesystem::path(d) / "summary.csv").string());
    p.profile = width_averaged_vx(read_table((std::filesystem::path(d) / "map_yz.csv").string()));
    p.regime = p.summary.get("regime").note;
    p.angle = p.value("angle_deg");
    runs.push_back(std::move(p));
  }
  std::sort(runs.begin(), runs.end(), [](const RunPoint& a, const RunPoint& b) { return a.angle < b.angle; });
  return runs;
}

//! A run's branch: by its label, or, given the angle from which a sweep's flows are convective (the
//! paper's reading of its own sweep), by its angle when it flows.
int branch_of_run(const RunPoint& r, std::optional<double> convective_from) {
  const int by_label = branch_of(r.regime);
  if (!convective_from || by_label < 0) return by_label;
  return r.angle >= *convective_from ? 1 : 0;
}

//! Every run's ⟨I⟩, μ and ν̄, with its branch (0 unidirectional, 1 convective, −1 neither).
Table mu_i_points(const std::vector<RunPoint>& runs, std::optional<double> convective_from) {
  std::vector<double> angle, i, ie, mu, mue, nu, nue, branch;
  for (const auto& r : runs) {
    angle.push_back(r.angle), branch.push_back(branch_of_run(r, convective_from));
    i.push_back(r.value("mean_inertial_number")), ie.push_back(r.error("mean_inertial_number"));
    mu.push_back(r.value("effective_friction")), mue.push_back(r.error("effective_friction"));
    nu.push_back(r.value("bulk_packing_fraction")), nue.push_back(r.error("bulk_packing_fraction"));
  }
  Table t;
  t.add("angle_deg", "degree", angle).add("inertial_number", "", i).add("inertial_number_error", "", ie)
      .add("effective_friction", "", mu).add("effective_friction_error", "", mue)
      .add("packing_fraction", "", nu).add("packing_fraction_error", "", nue).add("branch", "", branch);
  return t;
}

//! Bagnold's A of each run on a branch against its prediction from ⟨I⟩ and ν̄, and every such run's
//! profile collapsed by its fit.
void fit_bagnold_runs(const std::vector<RunPoint>& runs, double z0, Table& bagnold, Table& collapse) {
  std::vector<double> b_angle, b_A, b_Ae, b_vs, b_vse, b_vsm, b_vsme, b_h, b_r2, b_rms, b_pred, b_prede, b_ratio, b_ratioe;
  std::vector<double> c_angle, c_z, c_v, c_shape;
  for (const auto& r : runs) {
    if (branch_of(r.regime) < 0) continue;
    const BagnoldFit bf = fit_bagnold(r.profile.z, r.profile.vx, r.value("hydrostatic_height"), z0);
    const double cos_t = std::cos(r.angle * M_PI / 180);
    const double pred = bagnold_prediction(r.value("mean_inertial_number"), r.value("bulk_packing_fraction"), cos_t);
    const double pred_e = std::abs(pred) * std::hypot(r.error("mean_inertial_number") / r.value("mean_inertial_number"),
                                            0.5 * r.error("bulk_packing_fraction") / r.value("bulk_packing_fraction"));
    b_angle.push_back(r.angle), b_A.push_back(bf.A), b_Ae.push_back(bf.A_error);
    b_vs.push_back(bf.sliding_velocity), b_vse.push_back(bf.sliding_velocity_error);
    b_vsm.push_back(interpolate(r.profile.z, r.profile.vx, z0)), b_vsme.push_back(r.error("sliding_velocity"));
    b_h.push_back(bf.h_prime), b_r2.push_back(bf.r2), b_rms.push_back(bf.rms);
    b_pred.push_back(pred), b_prede.push_back(pred_e), b_ratio.push_back(bf.A / pred);
    b_ratioe.push_back(std::abs(bf.A / pred) * std::hypot(bf.A_error / bf.A, pred_e / pred));  // an error is ≥ 0, whatever the sign of A
    const auto& z = r.profile.z;
    const auto& vx = r.profile.vx;
    for (std::size_t k = 0; k < z.size(); ++k)
      if (z[k] >= z0 && z[k] <= r.value("hydrostatic_height") && std::isfinite(vx[k])) {
        c_angle.push_back(r.angle), c_z.push_back(z[k] - z0);
        c_v.push_back((vx[k] - bf.sliding_velocity) / bf.A), c_shape.push_back(bagnold_shape(z[k] - z0, bf.h_prime));
      }
  }
  bagnold.add("angle_deg", "degree", b_angle).add("A", "", b_A).add("A_error", "", b_Ae)
      .add("sliding_velocity_fit", "sqrt(gD)", b_vs).add("sliding_velocity_fit_error", "sqrt(gD)", b_vse)
      .add("sliding_velocity_measured", "sqrt(gD)", b_vsm).add("sliding_velocity_measured_error", "sqrt(gD)", b_vsme)
      .add("h_prime", "", b_h).add("r2", "", b_r2).add("rms", "sqrt(gD)", b_rms)
      .add("A_pred", "", b_pred).add("A_pred_error", "", b_prede).add("A_ratio", "", b_ratio).add("A_ratio_error", "", b_ratioe);
  collapse.add("angle_deg", "degree", c_angle).add("z_prime", "", c_z).add("v_over_A", "", c_v).add("shape", "", c_shape);
}

//! The two branches of μ(⟨I⟩) and ν̄(⟨I⟩), from the labels alone.
void fit_branches(const Table& points, Summary& s) {
  const auto& branch = points.column("branch");
  const char* names[2] = {"unidirectional", "convective"};
  for (int b = 0; b < 2; ++b) {
    std::vector<double> i, mu, mue, nu, nue;
    for (std::size_t k = 0; k < branch.size(); ++k)
      if (branch[k] == b)
        i.push_back(points.column("inertial_number")[k]), mu.push_back(points.column("effective_friction")[k]),
            mue.push_back(points.column("effective_friction_error")[k]), nu.push_back(points.column("packing_fraction")[k]),
            nue.push_back(points.column("packing_fraction_error")[k]);
    s.add(fmt::format("{}.points", names[b]), static_cast<double>(i.size()), 0, "", "runs on this branch");
    try {
      const MuIFit m = fit_mu_i(i, mu, usable_errors(mue));
      s.add(fmt::format("{}.mu_s", names[b]), m.mu_s, m.mu_s_error, "", "μ(I) = μ_s + (μ₂ − μ_s)/(1 + I₀/I)");
      s.add(fmt::format("{}.mu_2", names[b]), m.mu_2, m.mu_2_error, "", "");
      s.add(fmt::format("{}.I_0", names[b]), m.i_0, m.i_0_error, "", "");
      s.add(fmt::format("{}.mu_i_chi2", names[b]), m.chi2, 0, "", fmt::format("{} degrees of freedom", m.dof));
    } catch (const FitError& e) {
      s.add(fmt::format("{}.mu_s", names[b]), std::nan(""), std::nan(""), "", e.what());
    }
    try {
      const LinearFit l = fit_linear(i, nu, usable_errors(nue));
      s.add(fmt::format("{}.nu_intercept", names[b]), l.intercept, l.intercept_error, "", "ν̄ = a + b ⟨I⟩");
      s.add(fmt::format("{}.nu_slope", names[b]), l.slope, l.slope_error, "", "");
    } catch (const FitError& e) {
      s.add(fmt::format("{}.nu_intercept", names[b]), std::nan(""), std::nan(""), "", e.what());
    }
  }
}

//! The discontinuity: the last unidirectional angle against the first convective one above it.
void add_transition(const Table& points, Summary& s) {
  const auto& angle = points.column("angle_deg");
  const auto& branch = points.column("branch");
  const auto& i = points.column("inertial_number");
  const auto& ie = points.column("inertial_number_error");
  const auto& nu = points.column("packing_fraction");
  const auto& nue = points.column("packing_fraction_error");
  std::ptrdiff_t below = -1, above = -1;
  for (std::size_t k = 0; k < angle.size(); ++k) {
    if (branch[k] == 0) below = static_cast<std::ptrdiff_t>(k);
    if (branch[k] == 1 && above < 0 && below >= 0) above = static_cast<std::ptrdiff_t>(k);
  }
  if (below < 0 || above < 0) return;
  s.add("transition.angle_below", angle[below], 0, "degree", "last unidirectional angle");
  s.add("transition.angle_above", angle[above], 0, "degree", "first convective angle");
  s.add("transition.jump_I", i[above] - i[below], std::hypot(ie[above], ie[below]), "", "⟨I⟩ above − below");
  s.add("transition.jump_nu", nu[above] - nu[below], std::hypot(nue[above], nue[below]), "", "ν̄ above − below");
}

}  // namespace

int branch_of(const std::string& regime) {
  if (regime == "convective" || regime == "oscillating") return 1;
  if (regime == "unidirectional-layered" || regime == "unidirectional") return 0;
  return -1;
}

SweepFits fit_sweep(const std::vector<std::string>& dirs, std::optional<double> convective_from, double z0) {
  if (dirs.empty()) throw FitError("no analysis directories given");
  refuse_mixed_runs(dirs);
  const std::vector<RunPoint> runs = read_runs(dirs);
  SweepFits f;
  fit_bagnold_runs(runs, z0, f.bagnold, f.collapse);
  f.points = mu_i_points(runs, convective_from);
  fit_branches(f.points, f.parameters);
  add_transition(f.points, f.parameters);
  return f;
}

void write_sweep_fits(const std::string& out_dir, const SweepFits& f, const std::string& provenance) {
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path d(out_dir);
  write_table((d / "bagnold.csv").string(), f.bagnold, provenance);
  write_table((d / "collapse.csv").string(), f.collapse, provenance);
  write_table((d / "mu_i_points.csv").string(), f.points, provenance);
  write_summary((d / "fits.csv").string(), f.parameters, provenance);
}

}  // namespace flatchute::analysis
