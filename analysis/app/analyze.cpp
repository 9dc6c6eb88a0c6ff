#include "app/analyze.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "average/steady_state.hpp"
#include "io/averages_file.hpp"
#include "io/provenance.hpp"
#include "io/run_data.hpp"
#include "io/snapshot.hpp"
#include "io/window_file.hpp"

namespace flatchute::analysis {
namespace {

double block_error(const std::vector<FlowProfiles>& blocks, const std::string& name) {
  std::vector<double> v;
  for (const auto& b : blocks) v.push_back(b.scalars.at(name));
  return standard_error(v);
}

//! The window and its blocks' sums, from averages.h5 or from snapshots, and what the provenance says of them.
struct WindowBlocks {
  TimeWindow window;
  std::vector<WindowSums> blocks;
  std::string description;
  AveragesFile averages;  //!< when they come from averages.h5
  bool from_averages = false;
  std::optional<WindowFile> made;  //!< what window.h5 says of sums made from snapshots (their blocks aside)
  std::vector<std::string> warnings;  //!< what the window lacks
};

std::string options_text(const AnalyzeOptions& opt) {
  return window_file_options(opt.window, opt.from, opt.with_last, opt.blocks, opt.profiles.cell, opt.profiles.height,
                             opt.profiles.z_basal);
}

WindowSums empty_sums(const Config& c, const AnalyzeOptions& opt) {
  return WindowSums(GridYZ(c.width, opt.profiles.height, opt.profiles.cell, !c.side_walls), c.length, opt.profiles.z_basal);
}

//! A run committed without its snapshots, from the window.h5 its analysis wrote: the same sums, so
//! the same tables, when asked with the same options.
WindowBlocks blocks_from_window_file(const RunData& run, const std::string& path, const AnalyzeOptions& opt) {
  WindowFile file = read_window_file(path, options_text(opt), empty_sums(run.config, opt));
  WindowBlocks w;
  w.window = energy_window(run, file.start, file.end, opt.blocks);
  w.window.snapshots.assign(file.snapshots, 0);  // only their count is read from here on
  w.blocks = std::move(file.blocks);
  w.description = std::move(file.description);
  w.warnings = std::move(file.warnings);
  return w;
}

WindowBlocks blocks_from_snapshots(const RunData& run, const AnalyzeOptions& opt) {
  const Config& c = run.config;
  const std::string kept = (std::filesystem::path(run.dir) / "window.h5").string();
  if (run.snapshots.empty() && std::filesystem::exists(kept)) return blocks_from_window_file(run, kept, opt);
  WindowBlocks w;
  w.window = choose_window(run, opt.window, opt.from, opt.blocks, opt.with_last);
  // One pass over the snapshots: each goes into its block; the window is the blocks merged.
  const auto& snaps = w.window.snapshots;
  const int n_blocks = std::max(1, std::min<int>(opt.blocks, static_cast<int>(snaps.size())));
  w.blocks.assign(n_blocks, empty_sums(c, opt));
  for (std::size_t q = 0; q < snaps.size(); ++q) {
    const Snapshot s = read_snapshot(run.snapshots[snaps[q]]);
    if (s.grain_count() == 0) throw std::runtime_error(fmt::format("{}: no grains", run.snapshots[snaps[q]]));
    add_snapshot(w.blocks[q * n_blocks / snaps.size()], s);
  }
  w.description = fmt::format("window [{}, {}] sqrt(D/g), {} snapshots in {} blocks", w.window.start, w.window.end,
                              snaps.size(), n_blocks);
  // What the window lacks, said on stderr and in the summary: a run shorter than the window asked for,
  // snapshots missing inside it.
  if (opt.from < 0 && w.window.end - w.window.start < opt.window - 1e-9)
    w.warnings.push_back(fmt::format("the window asked for is the last {} sqrt(D/g), the run holds only [0, {}]: the "
                                     "window is clipped to [{}, {}]", opt.window, w.window.end, w.window.start, w.window.end));
  // Snapshots whose intervals fit in the window: a window ending between two snapshots holds the whole ones.
  const auto expected = static_cast<long>(std::floor((w.window.end - w.window.start) / c.snapshot_every + 1e-9));
  if (static_cast<long>(snaps.size()) < expected)
    w.warnings.push_back(fmt::format("{} of the {} snapshots the window [{}, {}] should hold are missing", expected -
                                     static_cast<long>(snaps.size()), expected, w.window.start, w.window.end));
  w.made = WindowFile{w.window.start, w.window.end, snaps.size(), w.description, w.warnings, options_text(opt), {}};
  return w;
}

//! A stopped flow's averages are of its deceleration, if of anything: the pile it became is what the
//! run shows, so its snapshots inside the interval that proved it at rest are analysed instead (the
//! window starts on a snapshot, so that each of its snapshots covers an interval inside it).
WindowBlocks blocks_of_pile(const RunData& run, const AnalyzeOptions& opt, AveragesFile averages) {
  const Config& c = run.config;
  if (run.series.time.empty()) throw std::runtime_error(fmt::format("{}: the time series is empty", run.dir));
  AnalyzeOptions at_rest = opt;
  // The rest interval's energy, its snapshots and the pile (pile.h5, the run's last snapshot).
  at_rest.from = std::max(0.0, run.series.time.back() - rest_interval(c.averaging.steady_interval));
  at_rest.with_last = true;
  WindowBlocks w = blocks_from_snapshots(run, at_rest);
  w.averages = std::move(averages);
  w.description = "the flow stopped (averages.h5): " + w.description;
  return w;
}

WindowBlocks blocks_from_averages(const RunData& run, const std::string& path, const AnalyzeOptions& opt) {
  WindowBlocks w;
  w.averages = read_averages(path);
  if (w.averages.state == "stopped") return blocks_of_pile(run, opt, std::move(w.averages));
  w.from_averages = true;
  if (w.averages.blocks.empty())
    throw std::runtime_error(fmt::format("{}: no block of the time averages is closed yet (state: {}); analyse the "
                                         "snapshots with --source snapshots", path, w.averages.state));
  for (auto& b : w.averages.blocks) w.blocks.push_back(std::move(b.sums));
  const double start = w.averages.blocks.front().start, end = w.averages.blocks.back().end;
  w.window = energy_window(run, start, end, static_cast<int>(w.blocks.size()));
  w.description = fmt::format("window [{}, {}] sqrt(D/g) from averages.h5 ({} blocks, {} samples, {})", start, end,
                              w.blocks.size(), w.blocks.size() * static_cast<std::size_t>(w.blocks.front().all.snapshots),
                              w.averages.started_steady ? "started on the steady-state test" : "started at a fixed time");
  return w;
}

//! The (y, z) map as a table, up to the first empty row of cells above the flow: the grid's empty top
//! (four fifths of the paper preset's 40 D at H̃ = 4) would be most of the table.
Table map_table(const FlowProfiles& p) {
  const std::size_t ny = p.y.size();
  std::size_t rows = 0;
  for (std::size_t k = 0; k < p.z.size(); ++k)
    for (std::size_t j = 0; j < ny; ++j)
      if (p.map_nu[k * ny + j] > 0) rows = k + 1;
  rows = std::min(p.z.size(), rows + 1);
  std::vector<double> yy, zz;
  for (std::size_t k = 0; k < rows; ++k)
    for (double y : p.y) yy.push_back(y), zz.push_back(p.z[k]);
  auto kept = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(rows * ny));
  };
  Table t;
  t.add("y", "D", yy).add("z", "D", zz).add("packing_fraction", "", kept(p.map_nu)).add("vx", "sqrt(gD)", kept(p.map_vx))
      .add("vy", "sqrt(gD)", kept(p.map_vy)).add("vz", "sqrt(gD)", kept(p.map_vz))
      .add("temperature", "gD", kept(p.map_temperature));
  return t;
}

//! The grains' volume per unit base area the grid holds (D): the mass holdup H̃ when no grain flies
//! above the grid's top; a grid too low for a thick or dilute flow would lose its top silently.
double grid_holdup(const FlowProfiles& p, const GridYZ& grid) {
  double h = 0;
  for (double nu : p.nu_z)
    if (std::isfinite(nu)) h += nu * grid.dz;
  return h;
}

//! The profiles over z and y, the (y, z) map, the wall's stresses and the run's energy series.
void add_profile_tables(RunAnalysis& a, const FlowProfiles& p, const RunData& run) {
  a.profile_z.add("z", "D", p.z)
      .add("packing_fraction", "", p.nu_z)
      .add("packing_fraction_smoothed", "", p.nu_z_smooth)
      .add("vx", "sqrt(gD)", p.vx_z)
      .add("vx_centre", "sqrt(gD)", p.vx_z_centre)
      .add("temperature", "gD", p.temperature_z)
      .add("pressure", "mg/D^2", p.pressure)
      .add("pressure_normalised", "D", p.pressure_normalised)
      .add("strain_rate", "sqrt(g/D)", p.strain_rate)
      .add("strain_rate_deviator", "sqrt(g/D)", p.strain_rate_deviator)
      .add("inertial_number", "", p.inertial_number);
  a.profile_y.add("y", "D", p.y).add("vx", "sqrt(gD)", p.vx_y).add("temperature_base", "gD", p.temperature_base_y);
  a.map_yz = map_table(p);
  a.wall_z.add("z", "D", p.wall_z).add("wall_friction", "", p.wall_friction)
      .add("normal_stress", "mg/D^2", p.wall_normal_stress).add("tangential_stress", "mg/D^2", p.wall_tangential_stress);
  std::vector<double> t, d, ke;
  for (std::size_t k = 0; k < run.series.time.size(); ++k)
    t.push_back(run.series.time[k]), d.push_back(run.series.distance[k]), ke.push_back(run.series.kinetic_energy[k]);
  a.energy.add("time", "sqrt(D/g)", t).add("distance", "D", d).add("kinetic_energy", "mgD", ke);
  a.profile_y.add("base_y", "D", p.base_y.size() == p.y.size() ? p.base_y : std::vector<double>(p.y.size(), std::nan("")));
  a.profile_y.add("base_pressure", "D", p.base_pressure.size() == p.y.size() ? p.base_pressure : std::vector<double>(p.y.size(), std::nan("")));
}

//! The channel, the window and where its sums come from, and what the window lacks (also said on stderr).
void summarise_setup(Summary& s, const Config& c, WindowBlocks& w, const FlowProfiles& p, const std::string& run_dir) {
  const TimeWindow& window = w.window;
  const GridYZ& grid = w.blocks.front().all.grid;
  s.add("angle_deg", c.angle_deg, 0, "degree", "inclination θ");
  s.add("tan_theta", std::tan(c.angle_deg * M_PI / 180), 0, "", "");
  s.add("mass_holdup", c.mass_holdup, 0, "D", "H̃");
  s.add("width", c.width, 0, "D", "W");
  s.add("side_walls", c.side_walls ? 1 : 0, 0, "", "1: flat side walls, 0: periodic y");
  s.add("bumpy_base", is_bumpy(c.base) ? 1 : 0, 0, "", "1: fixed grains on the base");
  s.add("window_start", window.start, 0, "sqrt(D/g)", "");
  s.add("window_end", window.end, 0, "sqrt(D/g)", "");
  s.add("snapshots", static_cast<double>(window.snapshots.size()), 0, "", "in the window (0: from averages.h5)");
  s.add("from_averages", w.from_averages ? 1 : 0, 0, "", "1: the run's online averages (averages.h5), 0: snapshots");
  s.add("blocks", static_cast<double>(w.blocks.size()), 0, "", "blocks of the window (the error bars)");
  const double held = grid_holdup(p, grid);
  s.add("grid_holdup", held, 0, "D", "grains' volume per base area inside the averaging grid (H̃ when it holds them all)");
  if (held < 0.99 * c.mass_holdup)
    w.warnings.push_back(fmt::format("the averaging grid ({} D high) holds {:.3g} D of the H̃ = {} D of grains: "
                                     "raise averaging.height (or --height)", grid.height, held, c.mass_holdup));
  std::string warnings;
  for (const auto& text : w.warnings) {
    fmt::print(stderr, "warning: {}: {}\n", run_dir, text);
    warnings += (warnings.empty() ? "" : "; ") + text;
  }
  s.add("warnings", static_cast<double>(w.warnings.size()), 0, "", warnings);
  if (!w.from_averages) return;
  s.add("window_started_steady", w.averages.started_steady ? 1 : 0, 0, "",
        w.averages.started_steady
            ? fmt::format("the energy was flat over the {} sqrt(D/g) before the window", c.averaging.steady_interval)
            : "not steady by averaging.latest_start, or a fixed start");
  s.add("averaging_complete", w.averages.state == "complete" ? 1 : 0, 0, "", "state when written: " + w.averages.state);
}

//! The window's energy and the flow's scalars, each with the standard error of its blocks.
void summarise_flow(Summary& s, const TimeWindow& window, const FlowProfiles& p, const std::vector<FlowProfiles>& blocks) {
  auto scalar = [&](const std::string& name, const std::string& units, const std::string& note) {
    s.add(name, p.scalars.at(name), block_error(blocks, name), units, note);
  };
  s.add("steady", window.steady ? 1 : 0, 0, "", fmt::format("drift {:.4g} mgD over the window", window.drift));
  s.add("kinetic_energy", window.kinetic_energy, window.kinetic_energy_error, "mgD", "mean per grain over the window");
  s.add("kinetic_energy_cv", window.kinetic_energy_cv, 0, "", "RMS fluctuation about the linear trend / mean over the window");
  scalar("sliding_velocity", "sqrt(gD)", "V_s = v_x(z0)");
  scalar("hydrostatic_height", "D", "H_p");
  scalar("velocity_max_height", "D", "H_v");
  scalar("bulk_packing_fraction", "", "ν̄ over the H_p fit window");
  scalar("hydrostatic_packing_fraction", "", "−slope of the P(z) fit");
  scalar("wall_friction", "", "μ̂_W = |F_t|/|F_n|");
  scalar("wall_friction_ratio", "", "μ̂_W H_p / W");
  scalar("mean_inertial_number", "", "⟨I⟩ over z0 < z < 6.5 D");
  scalar("effective_friction", "", "μ = tan θ − μ̂_W (H_p − z0)/W");
  scalar("basal_temperature", "gD", "T of the grains with centres below z_basal");
  scalar("deviator_relative_difference", "", "max over the bulk of (|⟨γ̇⟩| − |dev ⟨γ̇⟩|)/|⟨γ̇⟩|");
}

//! The regime's label and what it rests on: the roll pair, the layers and the energy's oscillation.
void summarise_regime(Summary& s, const Regime& regime, const TimeWindow& window, const Config& c, const RegimeCriteria& criteria) {
  s.add("regime", 0, 0, "", regime.label);
  const RollMeasure& rolls = regime.rolls;
  s.add("roll_amplitude", rolls.amplitude, rolls.error, "sqrt(gD)",
        c.side_walls ? "the map's projection on one roll pair of unit RMS speed; > 0: up along the walls (the paper's)"
                     : fmt::format("amplitude of v_z's transverse mode k = {} ({} rolls)", rolls.mode, 2 * rolls.mode));
  s.add("roll_mode", rolls.mode, 0, "", c.side_walls ? "1: one pair across the width" : "wavelengths across the width");
  s.add("roll_blocks_same_sign", rolls.blocks_same_sign, 0, "", fmt::format("of {} blocks", rolls.blocks));
  s.add("roll_threshold", rolls.threshold, 0, "", "standard errors the amplitude must exceed to count");
  s.add("roll_persistence", rolls.persistence, 0, "", "mean correlation of successive blocks' bulk maps");
  s.add("rolls_present", rolls.present ? 1 : 0, 0, "",
        fmt::format("beyond {:.3g} standard errors ({}% two-sided, {} blocks), same sign in every block",
                    rolls.threshold, 100 * criteria.confidence, rolls.blocks));
  s.add("layering", regime.layers.amplitude, regime.layers.error, "",
        fmt::format("amplitude of ν(z)'s layers in the bulk ({} D < z < H_p − 1 D)", criteria.layer_bottom));
  s.add("layer_spacing", regime.layers.wavelength, 0, "D", "wavelength of the layering peak");
  double least_block = window.block_fluctuation.empty() ? 0 : window.block_fluctuation[0];
  for (double f : window.block_fluctuation) least_block = std::min(least_block, f);
  s.add("kinetic_energy_block_fluctuation", least_block, 0, "", "least block's RMS about the window's trend / mean");
  s.add("kinetic_energy_trend_crossings", window.trend_crossings, 0, "", "");
}

}  // namespace

RunAnalysis analyse_run(const std::string& run_dir, const AnalyzeOptions& opt) {
  const RunData run = open_run(run_dir);
  const Config& c = run.config;
  const std::string averages_path = (std::filesystem::path(run_dir) / "averages.h5").string();
  const bool use_averages = opt.source == AverageSource::averages ||
                            (opt.source == AverageSource::automatic && std::filesystem::exists(averages_path));
  WindowBlocks w = use_averages ? blocks_from_averages(run, averages_path, opt) : blocks_from_snapshots(run, opt);
  const GridYZ& grid = w.blocks.front().all.grid;
  WindowSums total(grid, c.length, w.blocks.front().basal_height);
  std::vector<FlowProfiles> blocks;
  for (const auto& b : w.blocks) {
    total.merge(b);
    blocks.push_back(derive_profiles(b, c, opt.profiles));
  }
  const FlowProfiles p = derive_profiles(total, c, opt.profiles);
  RunAnalysis a;
  if (w.made) a.window_sums = std::move(w.made), a.window_sums->blocks = w.blocks;
  a.config = c;
  a.provenance = provenance_comment("flatchute-analysis", c) +
                 fmt::format("# analysis: {}, cell {} D, z0 {} D\n", w.description, grid.dy, opt.profiles.z0);
  add_profile_tables(a, p, run);
  summarise_setup(a.summary, c, w, p, run_dir);
  summarise_flow(a.summary, w.window, p, blocks);
  summarise_regime(a.summary, classify(w.window, p, blocks, c, opt.profiles, opt.criteria), w.window, c, opt.criteria);
  return a;
}

void write_run_analysis(const std::string& out_dir, const RunAnalysis& a) {
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path d(out_dir);
  write_table((d / "profile_z.csv").string(), a.profile_z, a.provenance);
  write_table((d / "profile_y.csv").string(), a.profile_y, a.provenance);
  write_table((d / "map_yz.csv").string(), a.map_yz, a.provenance);
  write_table((d / "wall_z.csv").string(), a.wall_z, a.provenance);
  write_table((d / "energy.csv").string(), a.energy, a.provenance);
  write_summary((d / "summary.csv").string(), a.summary, a.provenance);
  if (a.window_sums)
    write_window_file((d / "window.h5").string(), a.config, *a.window_sums);
  else
    std::filesystem::remove(d / "window.h5");
}

}  // namespace flatchute::analysis
