// flatchute-analyze: snapshots of one run → the paper's fields, profiles and scalars.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "io/provenance.hpp"
#include "io/table.hpp"

#include "app/analyze.hpp"
#include "core/config.hpp"
#include "io/command_line.hpp"

int main(int argc, char** argv) {
  using namespace flatchute::analysis;
  CLI::App app{
      "flatchute-analyze: turns the HDF5 snapshots of one run into the paper's fields and profiles\n"
      "(packing fraction, velocity, granular temperature, wall friction, pressure P(z), H_p, H_v, V_s,\n"
      "strain rate, inertial number I(z)), scalars with block-averaged error bars and a regime label.\n"
      "Writes CSV tables with a provenance header into RUN_DIR/analysis (or --out); docs/analysis.md.\n"
      "Exit status: 0 written, 1 a run that cannot be analysed (a message says why), 2 a bad command line."};
  std::string run_dir, out_dir;
  AnalyzeOptions o;
  app.add_option("run_dir", run_dir, "run directory written by flatchute-sim (required)");
  app.add_option("--out", out_dir, "output directory (default RUN_DIR/analysis)");
  app.add_option("--window", o.window, "averaging window at the end of the run, sqrt(D/g) (paper: 500)")->check(CLI::PositiveNumber);
  app.add_option("--from", o.from, "start the window at this time instead, sqrt(D/g)")->check(CLI::NonNegativeNumber);
  app.add_option("--blocks", o.blocks, "blocks of snapshots for the error bars")->check(CLI::Range(1, 1000));
  std::string source = "auto";
  app.add_option("--source", source,
                 "auto: the run's online averages (averages.h5) when it has them, else its snapshots; or averages; "
                 "or snapshots (--window, --from, --blocks, --cell and --height apply to snapshots)")
      ->check(CLI::IsMember({"auto", "averages", "snapshots"}));
  app.add_option("--cell", o.profiles.cell, "grid spacing in y and z, D")->check(CLI::PositiveNumber);
  app.add_option("--height", o.profiles.height, "top of the analysis grid, D")->check(CLI::PositiveNumber);
  app.set_version_flag("--version", flatchute::build_info() + analysis_build_info(),
                       "print the code version, build flags, compiler and library versions");
  if (const auto status = flatchute::parse_command_line(app, argc, argv)) return *status;
  if (run_dir.empty()) {
    fmt::print(stderr, "error: RUN_DIR is required (see --help)\n");
    return 2;
  }
  if (out_dir.empty()) out_dir = run_dir + "/analysis";
  o.source = source == "averages" ? AverageSource::averages
             : source == "snapshots" ? AverageSource::snapshots : AverageSource::automatic;
  try {
    const RunAnalysis a = analyse_run(run_dir, o);
    write_run_analysis(out_dir, a);
    const auto& s = a.summary;
    fmt::print("{}: θ = {}°, regime {}, steady {}, KE = {:.4g} ± {:.2g} mgD, H_p = {:.3g} D, μ̂_W = {:.3g}, ⟨I⟩ = {:.3g}\n",
               run_dir, s.get("angle_deg").value, s.get("regime").note, s.get("steady").value ? "yes" : "no",
               s.get("kinetic_energy").value, s.get("kinetic_energy").error, s.get("hydrostatic_height").value,
               s.get("wall_friction").value, s.get("mean_inertial_number").value);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
