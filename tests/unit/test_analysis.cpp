// The analysis on synthetic runs with closed-form answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <vector>

#include "app/analyze.hpp"
#include "app/run.hpp"
#include "io/run_data.hpp"
#include "io/snapshot.hpp"
#include "unit/synthetic_run.hpp"
#include "average/steady_state.hpp"

using namespace flatchute;
using namespace flatchute::analysis;
using Catch::Matchers::Contains;

namespace {

constexpr double pi6 = std::numbers::pi / 6;

Config synthetic_config(bool side_walls, int layers, double width = 10) {
  return test::config_with({"geometry.length=6", fmt::format("geometry.width={}", width), "geometry.angle_deg=20",
                            fmt::format("geometry.side_walls={}", side_walls ? "true" : "false"),
                            "grains.polydispersity=0", fmt::format("grains.mass_holdup={}", layers * pi6),
                            "output.snapshot_every=10", "output.checkpoint_every=10", "output.wall_bin_height=20"});
}

//! Mean layer offset of the synthetic lattice over the snapshots in the window (k = 1..n).
double mean_offset(int snapshots) {
  double s = 0;
  for (int k = 1; k <= snapshots; ++k) s += 0.5 + (k + 0.5) / snapshots;
  return s / snapshots;
}

double at(const Table& t, const std::string& column, double z) {
  const auto& zs = t.column("z");
  const auto& v = t.column(column);
  for (std::size_t k = 0; k < zs.size(); ++k)
    if (std::abs(zs[k] - z) < 1e-9) return v[k];
  FAIL("no row at z = " << z);
  return 0;
}

AnalyzeOptions options() {
  AnalyzeOptions o;
  o.window = 160;
  o.profiles.height = 20;
  return o;
}

}  // namespace

TEST_CASE("linear shear on a lattice: nu, v, strain rate, P, H_p and I", "[analysis]") {
  const auto dir = test::scratch_dir("analysis_shear");
  test::SyntheticRun run;
  run.config = synthetic_config(false, 10);
  run.layers = 10;
  run.velocity = [](double, double z, std::uint64_t, int) { return test::Velocity{2 + 0.5 * z, 0, 0}; };
  run.write(dir);
  const RunAnalysis a = analyse_run(dir.string(), options());
  const double h_p = mean_offset(16) + 9 + 0.5, cos_t = std::cos(20 * M_PI / 180);
  for (double z : {3.125, 5.125, 7.875}) {
    INFO("z = " << z);
    CHECK(at(a.profile_z, "packing_fraction_smoothed", z) == Approx(pi6).epsilon(0.01));
    CHECK(at(a.profile_z, "vx", z) == Approx(2 + 0.5 * z).epsilon(0.002));
    CHECK(at(a.profile_z, "strain_rate", z) == Approx(0.5).epsilon(0.01));
    CHECK(at(a.profile_z, "strain_rate_deviator", z) == Approx(0.5).epsilon(0.01));
    CHECK(at(a.profile_z, "pressure_normalised", z) == Approx(pi6 * (h_p - z)).epsilon(0.01));
    // I = γ̇ / sqrt(P/ρ_g) with P = ρ_g g cos θ ν (H_p − z)
    CHECK(at(a.profile_z, "inertial_number", z) == Approx(0.5 / std::sqrt(cos_t * pi6 * (h_p - z))).epsilon(0.02));
  }
  const Summary& s = a.summary;
  CHECK(s.get("hydrostatic_height").value == Approx(h_p).margin(0.05));
  CHECK(s.get("hydrostatic_packing_fraction").value == Approx(pi6).epsilon(0.01));
  CHECK(s.get("bulk_packing_fraction").value == Approx(pi6).epsilon(0.02));
  CHECK(s.get("sliding_velocity").value == Approx(2 + 0.5 * 1.5).epsilon(0.005));
  CHECK(s.get("deviator_relative_difference").value < 1e-3);
  CHECK(s.get("steady").value == 1);
  CHECK(s.get("kinetic_energy").value == Approx(1.0));
  CHECK(s.get("regime").note != "convective");
}

TEST_CASE("random thermal velocities give T = a^2/2", "[analysis]") {
  const auto dir = test::scratch_dir("analysis_thermal");
  test::SyntheticRun run;
  run.config = synthetic_config(false, 8, 20);
  const double a = 0.4;  // components uniform in [-a, a]: variance a²/3 each, T = ½ · 3 a²/3
  run.velocity = [a](double, double, std::uint64_t id, int k) {
    return test::Velocity{a * test::noise(id, k, 0), a * test::noise(id, k, 1), a * test::noise(id, k, 2)};
  };
  run.write(dir);
  const RunAnalysis r = analyse_run(dir.string(), options());
  for (double z : {2.125, 4.125, 6.125}) {
    INFO("z = " << z);
    CHECK(at(r.profile_z, "temperature", z) == Approx(a * a / 2).epsilon(0.05));  // ~2000 samples a cell row
    CHECK(std::abs(at(r.profile_z, "vx", z)) < 0.02);
  }
  CHECK(std::isnan(at(r.profile_z, "temperature", 1.125)));  // not computed below z0 (paper)
  CHECK(r.summary.get("basal_temperature").value == Approx(a * a / 2).epsilon(0.06));
}

namespace {

//! Velocities of a roll pattern ψ = −A sin(2π k y/W) sin(π z/H) (A > 0: up along the walls, the
//! paper's orientation, for k = 1) on a plug flow of 3 sqrt(gD), with noise of amplitude `noise` per
//! grain and component.
test::VelocityField rolls(double amplitude, double width, double height, int k = 1, double noise = 0.2) {
  return [=](double y, double z, std::uint64_t id, int snap) {
    const double q = 2 * M_PI * k / width;
    const double vy = -amplitude * std::sin(q * y) * std::cos(M_PI * z / height) * M_PI / height;
    const double vz = amplitude * std::cos(q * y) * std::sin(M_PI * z / height) * q;
    return test::Velocity{3 + noise * test::noise(id, snap, 0), vy + noise * test::noise(id, snap, 1),
                          vz + noise * test::noise(id, snap, 2)};
  };
}

Summary analyse_synthetic(const std::string& name, bool side_walls, double width, const test::VelocityField& v,
                          bool layered = false, double roll_transport = RegimeCriteria{}.roll_transport) {
  const auto dir = test::scratch_dir(name);
  test::SyntheticRun run;
  run.config = synthetic_config(side_walls, 8, width);
  run.velocity = v;
  run.layered = layered;
  run.write(dir);
  AnalyzeOptions o = options();
  o.criteria.roll_transport = roll_transport;
  return analyse_run(dir.string(), o).summary;
}

}  // namespace

TEST_CASE("a roll pair is found with its orientation, weak rolls at 3 sigma, none in pure noise", "[analysis][regime]") {
  const double W = 12, H = 8.5;
  for (double sign : {1.0, -1.0}) {
    const Summary s = analyse_synthetic("rolls_pair", true, W, rolls(sign * 1.0, W, H));
    INFO("orientation " << sign << ": amplitude " << s.get("roll_amplitude").value << " ± " << s.get("roll_amplitude").error);
    CHECK(s.get("regime").note == "convective");
    CHECK(s.get("roll_amplitude").value * sign > 0);
    CHECK(s.get("roll_blocks_same_sign").value == 5);
    CHECK(s.get("roll_persistence").value > 0.9);
  }
  // Rolls a tenth as strong as the noise of a single grain: found, beyond three standard errors.
  const Summary weak = analyse_synthetic("rolls_weak", true, W, rolls(0.05, W, H));
  INFO("weak: " << weak.get("roll_amplitude").value << " ± " << weak.get("roll_amplitude").error);
  CHECK(weak.get("rolls_present").value == 1);
  CHECK(weak.get("roll_amplitude").value > 3 * weak.get("roll_amplitude").error);
  // The same rolls, significant but carrying grains across by less than the transport asked for: none.
  const double carried = weak.get("roll_amplitude").value * 1000;  // far beyond the window's (≤ 160 time units)
  const Summary slow = analyse_synthetic("rolls_slow", true, W, rolls(0.05, W, H), false, carried);
  CHECK(slow.get("rolls_present").value == 0);
  const Summary noise = analyse_synthetic("rolls_noise", true, W, rolls(0.0, W, H));
  INFO("noise: " << noise.get("roll_amplitude").value << " ± " << noise.get("roll_amplitude").error);
  CHECK(noise.get("rolls_present").value == 0);
  CHECK(noise.get("regime").note != "convective");
  CHECK(std::abs(noise.get("roll_persistence").value) < 0.3);
}

TEST_CASE("periodic y: the rolls' dominant transverse mode, with any count of rolls", "[analysis][regime]") {
  const double W = 16, H = 8.5;
  const Summary four = analyse_synthetic("rolls_periodic", false, W, rolls(0.5, W, H, 2));
  CHECK(four.get("regime").note == "convective");
  CHECK(four.get("roll_mode").value == 2);
  const Summary noise = analyse_synthetic("rolls_periodic_noise", false, W, rolls(0.0, W, H, 2));
  INFO("noise: mode " << noise.get("roll_mode").value << ", " << noise.get("roll_amplitude").value << " ± "
                      << noise.get("roll_amplitude").error);
  CHECK(noise.get("rolls_present").value == 0);
}

TEST_CASE("layers fixed in planes one diameter apart are layered, a uniform bulk is not", "[analysis][regime]") {
  const double W = 12, H = 8.5;
  const Summary layers = analyse_synthetic("layers_fixed", true, W, rolls(0.0, W, H), true);
  INFO("layering " << layers.get("layering").value << " at " << layers.get("layer_spacing").value << " D");
  CHECK(layers.get("regime").note == "unidirectional-layered");
  CHECK(layers.get("layering").value > 0.1);
  CHECK(layers.get("layer_spacing").value == Approx(1.0).margin(0.02));
  const Summary uniform = analyse_synthetic("layers_uniform", true, W, rolls(0.0, W, H));
  INFO("uniform: layering " << uniform.get("layering").value);
  CHECK(uniform.get("layering").value < 0.02);
  CHECK(uniform.get("regime").note == "unidirectional");
}

TEST_CASE("stopped and oscillating runs are labelled from the kinetic energy", "[analysis]") {
  const auto dir = test::scratch_dir("analysis_energy");
  test::SyntheticRun run;
  run.config = synthetic_config(false, 6);
  run.kinetic_energy = [](double) { return 1e-5; };
  run.write(dir);
  CHECK(analyse_run(dir.string(), options()).summary.get("regime").note == "stopped");
  std::filesystem::remove_all(dir);
  run.kinetic_energy = [](double t) { return 50 * (1 + 0.4 * std::sin(t / 3)); };
  run.write(dir);
  const auto s = analyse_run(dir.string(), options()).summary;
  CHECK(s.get("regime").note == "oscillating");
  CHECK(s.get("kinetic_energy_cv").value == Approx(0.4 / std::sqrt(2)).epsilon(0.1));
  // A slow transient, curved about its trend as much as that oscillation fluctuates, is not one; nor
  // an oscillation that dies out within the window.
  for (auto transient : {std::function<double(double)>([](double t) { return 50 * (1 + 3 * std::exp(-t / 25)); }),
                         std::function<double(double)>([](double t) { return 50 * (1 + 0.8 * std::exp(-t / 15) * std::sin(t / 3)); })}) {
    std::filesystem::remove_all(dir);
    run.kinetic_energy = transient;
    run.write(dir);
    const auto t = analyse_run(dir.string(), options()).summary;
    INFO("cv " << t.get("kinetic_energy_cv").value << ", least block " << t.get("kinetic_energy_block_fluctuation").value
               << ", crossings " << t.get("kinetic_energy_trend_crossings").value);
    CHECK(t.get("kinetic_energy_cv").value > 0.1);
    CHECK(t.get("regime").note != "oscillating");
  }
}

TEST_CASE("wall friction, base pressure and the walls' share of the force balance", "[analysis]") {
  const double mu = 0.3, support = 0.01;  // tangential/normal; downward drag per bin on each wall (mg)
  auto with_walls = [&](bool drag) {
    return [=](Snapshot& s) {
      const std::size_t bins = s.wall_normal[left_wall].size() / 3;
      for (std::size_t k = 0; k < bins; ++k) {
        const double z = (k + 0.5) * s.wall_bin_width, f = z < 8 ? 0.2 * (8 - z) : 0.0;
        s.wall_normal[left_wall][3 * k + 1] = -f, s.wall_normal[right_wall][3 * k + 1] = f;
        s.wall_tangential[left_wall][3 * k] = mu * f, s.wall_tangential[right_wall][3 * k] = mu * f;
        if (drag && z < 8) s.wall_tangential[left_wall][3 * k + 2] = s.wall_tangential[right_wall][3 * k + 2] = -support;
      }
      const std::size_t base = s.wall_normal[base_wall].size() / 3;
      for (std::size_t k = 0; k < base; ++k)
        s.wall_normal[base_wall][3 * k + 2] = -(1 + 0.3 * std::cos(2 * M_PI * (k + 0.5) / base));
    };
  };
  test::SyntheticRun run;
  run.config = synthetic_config(true, 8);
  run.walls = with_walls(false);
  const auto plain = test::scratch_dir("analysis_walls"), dragged = test::scratch_dir("analysis_walls_drag");
  run.write(plain);
  run.walls = with_walls(true);
  run.write(dragged);
  const RunAnalysis a = analyse_run(plain.string(), options()), b = analyse_run(dragged.string(), options());
  CHECK(a.summary.get("wall_friction").value == Approx(mu));
  for (double f : a.wall_z.column("wall_friction"))
    if (std::isfinite(f)) CHECK(f == Approx(mu));
  CHECK(a.summary.get("effective_friction").value ==
        Approx(std::tan(20 * M_PI / 180) - mu * (a.summary.get("hydrostatic_height").value - 1.5) / 10));
  double mean = 0;
  const auto& pb = a.profile_y.column("base_pressure");
  for (double v : pb) mean += v / pb.size();
  CHECK(mean == Approx(run.config.mass_holdup).epsilon(1e-3));
  CHECK(pb.front() > pb[pb.size() / 2]);  // the prescribed profile peaks at the edges
  // P(z) L W = weight above z − the walls' upward pull on the grains above z.
  const double z = 4.125, bins_above = (8 - z) / run.config.wall_bin_width;
  const double expected_drop = 2 * support * bins_above / (run.config.length * run.config.width);
  CHECK(at(a.profile_z, "pressure", z) - at(b.profile_z, "pressure", z) == Approx(expected_drop).epsilon(1e-6));
}

TEST_CASE("bad run directories give clear errors", "[analysis]") {
  CHECK_THROWS_WITH(analyse_run("/nonexistent/run", options()), Contains("does not exist"));
  const auto dir = test::scratch_dir("analysis_bad");
  std::ofstream(dir / "summary.csv") << "a file\n";
  CHECK_THROWS_WITH(analyse_run((dir / "summary.csv").string(), options()), Contains("is a file, not a run directory"));
  test::SyntheticRun run;
  run.config = synthetic_config(false, 4);
  run.snapshots = 4;
  run.write(dir);
  AnalyzeOptions late = options();
  late.from = 1000;
  CHECK_THROWS_WITH(analyse_run(dir.string(), late), Contains("empty"));
  const auto last = dir / "snapshots/snap_000004.h5";
  const std::string bytes = test::file_bytes(last);
  std::ofstream(last, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 3);
  CHECK_THROWS_WITH(analyse_run(dir.string(), options()), Contains("snap_000004.h5"));
  std::ofstream(dir / "series.csv", std::ios::trunc) << "time,energy\n1,2\n";
  CHECK_THROWS_WITH(analyse_run(dir.string(), options()), Contains("not a flatchute series header"));
  std::filesystem::remove(dir / "config.toml");
  CHECK_THROWS_WITH(analyse_run(dir.string(), options()), Contains("no config.toml"));
}

namespace {
//! Largest difference between two tables' columns of the same name, relative to the column's scale.
double table_difference(const Table& a, const Table& b) {
  double worst = 0;
  for (const auto& col : a.columns) {
    const auto& other = b.column(col.name);
    REQUIRE(other.size() == col.values.size());
    double scale = 1e-300;
    for (double v : col.values)
      if (std::isfinite(v)) scale = std::max(scale, std::abs(v));
    for (std::size_t k = 0; k < other.size(); ++k) {
      INFO(col.name << " row " << k);
      REQUIRE(std::isfinite(col.values[k]) == std::isfinite(other[k]));
      if (std::isfinite(other[k])) worst = std::max(worst, std::abs(col.values[k] - other[k]) / scale);
    }
  }
  return worst;
}
}  // namespace

TEST_CASE("a real run's online averages give the tables of its snapshots taken at the sampling times", "[analysis][averaging]") {
  // Grains poured on a 20° base, sampled every 0.1 and snapshot at the same instants: the window
  // (1, 2.5] in three blocks from averages.h5, and from the 15 snapshots in three blocks of five.
  const Config c = test::config_with(
      {"geometry.length=6", "geometry.width=10", "grains.mass_holdup=2", "initial.drop_height=0.7",
       "geometry.angle_deg=20", "run.duration=2.5", "output.snapshot_every=0.1", "output.checkpoint_every=0.5",
       "output.series_every=0.05", "averaging.sample_every=0.1", "averaging.block=0.5", "averaging.window=1.5",
       "averaging.start=1.0", "averaging.height=20"});
  const auto dir = test::scratch_dir("averages_vs_snapshots");
  run_simulation(c, (dir / "run").string(), {.progress = false});
  AnalyzeOptions from_averages = options();
  from_averages.source = AverageSource::averages;
  AnalyzeOptions from_snapshots = options();
  from_snapshots.source = AverageSource::snapshots;
  from_snapshots.from = 1.0, from_snapshots.blocks = 3;
  const RunAnalysis a = analyse_run((dir / "run").string(), from_averages);
  const RunAnalysis s = analyse_run((dir / "run").string(), from_snapshots);
  CHECK(a.summary.get("from_averages").value == 1);
  CHECK(s.summary.get("snapshots").value == 15);
  CHECK(table_difference(a.profile_z, s.profile_z) < 1e-12);
  CHECK(table_difference(a.profile_y, s.profile_y) < 1e-12);
  CHECK(table_difference(a.map_yz, s.map_yz) < 1e-12);
  CHECK(table_difference(a.wall_z, s.wall_z) < 1e-12);
  for (const auto& e : s.summary.entries) {
    if (e.quantity == "snapshots" || e.quantity == "from_averages" || !std::isfinite(e.value)) continue;
    INFO(e.quantity);
    CHECK(a.summary.get(e.quantity).value == Approx(e.value).epsilon(1e-10).margin(1e-12));
    if (std::isfinite(e.error)) CHECK(a.summary.get(e.quantity).error == Approx(e.error).epsilon(1e-8).margin(1e-12));
  }
}

TEST_CASE("steady state: a plateau with noise or slow fluctuations is steady, a hump, a decay, a rise and a drop's burst then a rise are not", "[analysis][steady]") {
  std::vector<double> t, plateau, slow, hump, decay, rise, burst;
  for (int k = 0; k <= 400; ++k) {
    const double tk = 0.5 * k, noise = 0.05 * std::sin(1.7 * k) + 0.03 * std::cos(0.61 * k);
    t.push_back(tk);
    plateau.push_back(1.0 + noise);
    hump.push_back(0.9 * std::sin(std::numbers::pi * tk / 200) + 0.3 * noise);  // a rise to 0.9 at t = 100, then a decay
    decay.push_back(0.74 * std::exp(-(tk) / 290) + 0.3 * noise);          // the 13° run's 0.74 -> 0.37 in 200
    rise.push_back(1.0 + tk / 400 + noise);
    slow.push_back(1.0 + 0.04 * std::sin(2 * std::numbers::pi * tk / 100) + 0.1 * noise);  // the quick 15° run's
    burst.push_back((tk < 5 ? 3 * std::sin(std::numbers::pi * tk / 5) : 0.4 + tk / 400) + 0.3 * noise);  // a drop
  }
  CHECK(steady_stretch(t.data(), plateau.data(), t.size()));
  CHECK(steady_stretch(t.data(), slow.data(), t.size()));
  CHECK_FALSE(steady_stretch(t.data(), hump.data(), t.size()));
  CHECK(energy_trend(t.data(), hump.data(), t.size()).steady());  // the one-line test alone is fooled
  CHECK_FALSE(steady_stretch(t.data(), decay.data(), t.size()));
  CHECK_FALSE(steady_stretch(t.data(), rise.data(), t.size()));
  CHECK_FALSE(steady_stretch(t.data(), burst.data(), t.size()));
}

TEST_CASE("at rest: 20 time units below 1e-5 mgD without drifting, not a creeping, sliding or short-lived stillness", "[analysis][steady]") {
  // Rows every 0.5 over [0, 40]: the pile's energy and its grains' mean distance along x.
  std::vector<double> t, still, creeping, restart, x_still, x_sliding;
  for (int k = 0; k <= 80; ++k) {
    const double tk = 0.5 * k;
    t.push_back(tk);
    still.push_back(1e-3 * std::exp(-tk));                    // 10⁻⁵ mgD from t ≈ 4.6 on
    creeping.push_back(tk < 10 ? 1e-3 : 2e-5);                // the H̃ = 20 pile's creep, 10⁻⁴-ish
    restart.push_back(tk < 30 ? 1e-9 : 1e-2);                 // still for 30, then it moves
    x_still.push_back(5.0 + 1e-4 * std::sin(tk));             // vibrating in place
    x_sliding.push_back(5.0 + 0.002 * tk);                    // a block at 0.002 sqrt(gD): 0.04 D in 20
  }
  const double interval = rest_interval(200.0);
  CHECK(interval == 20.0);
  CHECK(rest_interval(2.0) == 2.0);
  auto rest_at = [&](const std::vector<double>& ke, const std::vector<double>& x, double time) {
    const std::size_t n = static_cast<std::size_t>(time / 0.5) + 1;
    return at_rest(t.data(), ke.data(), x.data(), n, interval);
  };
  CHECK_FALSE(rest_at(still, x_still, 24.0));  // below 10⁻⁵ only since t ≈ 4.6: 19.4 time units
  CHECK(rest_at(still, x_still, 25.0));
  CHECK_FALSE(rest_at(still, x_sliding, 40.0));  // quiet, but sliding as a block
  CHECK_FALSE(rest_at(creeping, x_still, 40.0));  // 2·10⁻⁵ mgD: creeping
  CHECK(rest_at(restart, x_still, 25.0));         // still since the start: at rest from t = 20 on...
  CHECK_FALSE(rest_at(restart, x_still, 31.0));   // ...and not once it moves
  CHECK_FALSE(rest_at(restart, x_still, 19.5));   // nothing is at rest before a whole interval has passed
}

TEST_CASE("a flow that stops, before its window or inside it, is a stopped run analysed from its pile at rest", "[analysis][averaging]") {
  // Grains dropped on a level base settle within a few time units; the pile then passes the
  // steady-state test, and without the stop test it would be averaged as a steady flow.
  const std::vector<std::string> common = test::settling_pile({"averaging.height=20"});
  for (const std::string start : {"averaging.latest_start=30", "averaging.start=1.0"}) {
    INFO(start);
    auto overrides = common;
    overrides.push_back(start);
    const auto dir = test::scratch_dir("stopped_flow");
    run_simulation(test::config_with(overrides), (dir / "run").string(), {.progress = false});
    const RunData run = open_run((dir / "run").string());
    // It ends at the first sample (every 0.1) at which its series has been at rest over the rest interval.
    const auto& series = run.series;
    std::size_t first = 1;
    while (first <= series.time.size() &&
           !at_rest(series.time.data(), series.kinetic_energy.data(), series.distance.data(), first, rest_interval(2.0)))
      ++first;
    REQUIRE(first <= series.time.size());
    CHECK(series.time.back() >= series.time[first - 1] - 1e-9);
    CHECK(series.time.back() <= series.time[first - 1] + 0.1 + 1e-9);
    CHECK(series.time.back() < 40);
    std::ifstream finished(dir / "run" / "finished.txt");
    std::string line;
    std::getline(finished, line);
    CHECK_THAT(line, Contains("the flow stopped"));
    const RunAnalysis a = analyse_run((dir / "run").string(), options());
    CHECK(a.summary.get("regime").note == "stopped");
    CHECK(a.summary.get("from_averages").value == 0);
    CHECK_THAT(a.provenance, Contains("the flow stopped (averages.h5)"));
    // The grid holds the whole pile, H̃ = 2 D of grains; a grid 1 D high holds less than half and says so.
    CHECK(a.summary.get("grid_holdup").value == Approx(2.0).epsilon(0.01));
    CHECK(a.summary.get("warnings").value == 0);
    AnalyzeOptions low = options();
    low.profiles.height = 1.0;
    const Summary cut = analyse_run((dir / "run").string(), low).summary;
    CHECK(cut.get("grid_holdup").value < 1.0);
    CHECK_THAT(cut.get("warnings").note, Contains("raise averaging.height"));
    // It stopped between two snapshots: its pile is in pile.h5, with the walls' forces since the last
    // snapshot, and is all the analysis needs once the snapshots are gone (a campaign run resumed on
    // another machine has only those of its last sitting).
    const Snapshot pile = read_snapshot((dir / "run" / "pile.h5").string());
    CHECK(pile.time == Approx(run.series.time.back()));
    CHECK(pile.wall_steps > 0);
    CHECK(pile.wall_steps < 10000);  // since the last snapshot (output.snapshot_every = 1 = 10^4 steps)
    std::filesystem::remove_all(dir / "run" / "snapshots");
    const Summary from_pile = analyse_run((dir / "run").string(), options()).summary;
    CHECK(from_pile.get("regime").note == "stopped");
    CHECK(from_pile.get("snapshots").value == 1);
    CHECK(from_pile.get("grid_holdup").value == Approx(2.0).epsilon(0.01));
    CHECK(a.summary.get("snapshots").value == 2);  // with its snapshots: the one at rest inside the interval, and the pile
    // Going on past the stop, the run is no longer at rest where the pile was taken: pile.h5 goes.
    auto past = overrides;
    past.push_back("run.stop_when_averaged=false");
    run_simulation(test::config_with(past), (dir / "run").string(),
                   {.resume = true, .progress = false, .stop_after_step = pile.step + 10});
    CHECK_FALSE(std::filesystem::exists(dir / "run" / "pile.h5"));
    std::filesystem::remove_all(dir);
  }
}

TEST_CASE("a stopped run committed without its snapshots is analysed again from its window.h5 to the same tables", "[analysis][averaging]") {
  const auto dir = test::scratch_dir("stopped_window");
  run_simulation(test::config_with(test::settling_pile({"averaging.height=20", "averaging.start=1.0"})),
                 (dir / "run").string(), {.progress = false});
  write_run_analysis((dir / "tables").string(), analyse_run((dir / "run").string(), options()));
  REQUIRE(std::filesystem::exists(dir / "tables" / "window.h5"));
  // What a campaign commits of it: the run's config, series and averages, the tables and window.h5.
  std::filesystem::create_directories(dir / "committed");
  for (const char* name : {"config.toml", "series.csv", "averages.h5"})
    std::filesystem::copy_file(dir / "run" / name, dir / "committed" / name);
  std::filesystem::copy_file(dir / "tables" / "window.h5", dir / "committed" / "window.h5");
  std::filesystem::create_directories(dir / "again");  // holding an earlier analysis's window.h5
  std::filesystem::copy_file(dir / "tables" / "window.h5", dir / "again" / "window.h5");
  write_run_analysis((dir / "again").string(), analyse_run((dir / "committed").string(), options()));
  for (const char* table : {"profile_z.csv", "profile_y.csv", "map_yz.csv", "wall_z.csv", "energy.csv", "summary.csv"}) {
    INFO(table);
    CHECK(test::file_bytes(dir / "again" / table) == test::file_bytes(dir / "tables" / table));
  }
  // Its sums are read, not made: no window.h5 of its own (and none left from an earlier analysis).
  CHECK_FALSE(std::filesystem::exists(dir / "again" / "window.h5"));
  // Other options would need other sums: refused, naming both.
  AnalyzeOptions finer = options();
  finer.profiles.cell = 0.5;
  CHECK_THROWS_WITH(analyse_run((dir / "committed").string(), finer),
                    Contains("cell 0.25") && Contains("cell 0.5") && Contains("analyse the run's snapshots"));
  std::filesystem::remove_all(dir);
}
