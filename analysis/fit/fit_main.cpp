// flatchute-fit: the fits across a sweep of analysed runs.
#include <filesystem>
#include <optional>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "io/provenance.hpp"
#include "io/table.hpp"

#include "core/version.hpp"
#include "fit/sweep.hpp"
#include "io/command_line.hpp"

int main(int argc, char** argv) {
  using namespace flatchute::analysis;
  CLI::App app{
      "flatchute-fit: fits across analysed runs (the analysis directories of flatchute-analyze):\n"
      "Bagnold constant A(θ) with V_s free, the collapse, A/A_pred, the two-branch μ(⟨I⟩) law and\n"
      "ν̄(⟨I⟩) lines (branches from the regime labels, or from --convective-from), the jump at the\n"
      "transition and θ_min. A is fitted to the width-averaged v_x(z) of map_yz.csv (docs/check.md).\n"
      "Writes bagnold.csv, collapse.csv, mu_i_points.csv and fits.csv into --out.\n"
      "Exit status: 0 written, 1 runs that cannot be fitted together (a message says why), 2 a bad command line."};
  std::vector<std::string> dirs;
  std::string out;
  std::optional<double> convective_from;
  app.add_option("analysis_dirs", dirs, "analysis directories, one per run (required)");
  app.add_option("--out", out, "output directory (required)");
  app.add_option("--convective-from", convective_from,
                 "angle (degree) from which the flowing runs are on the convective branch, below it on the "
                 "unidirectional one (the paper's sweep: 18, its oscillating 18° with the convective points); "
                 "default: each run's regime label")
      ->check(CLI::Range(0.0, 90.0));
  app.set_version_flag("--version", flatchute::build_info() + analysis_build_info(),
                       "print the code version, build flags, compiler and library versions");
  if (const auto status = flatchute::parse_command_line(app, argc, argv)) return *status;
  if (dirs.empty() || out.empty()) {
    fmt::print(stderr, "error: ANALYSIS_DIR... and --out DIR are required (see --help)\n");
    return 2;
  }
  try {
    const SweepFits f = fit_sweep(dirs, convective_from);
    std::string provenance = fmt::format("# format: flatchute-fits v1\n# code_commit: {}{}\n", flatchute::code_commit(),
                                         flatchute::code_dirty() ? " (dirty)" : "");
    // Input runs by name only: the same results moved elsewhere (an audit replay) give the same bytes.
    for (const auto& d : dirs) provenance += "# input: " + std::filesystem::path(d).filename().string() + "\n";
    write_sweep_fits(out, f, provenance);
    for (const auto& e : f.parameters.entries)
      fmt::print("{:32} {:>12.5g} ± {:<10.3g} {}\n", e.quantity, e.value, e.error, e.note);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
