// Same config + same seed => same bytes, whatever the thread count; a resumed run => the same bytes.
#include <catch2/catch.hpp>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "app/run.hpp"
#include "core/version.hpp"
#include "helpers.hpp"
#include "integrate/simulation.hpp"
#include "average/steady_state.hpp"
#include "core/initial.hpp"
#include "io/initial_state.hpp"
#include "io/snapshot.hpp"
#include "walls/wall_force_profile.hpp"

using namespace flatchute;

namespace {
Config channel(std::vector<std::string> extra) {
  std::vector<std::string> o = {"geometry.length=6", "geometry.width=8", "geometry.angle_deg=21",
                                "run.duration=0.6", "output.snapshot_every=0.1", "output.checkpoint_every=0.2",
                                "output.series_every=0.01", "initial.drop_height=0.8"};
  o.insert(o.end(), extra.begin(), extra.end());
  return test::config_with(o);
}

// Grains dropped from the lowest height allowed, onto a base at 12°: the first land at t ≈ 0.35,
// and until t = 3 the pile gathers, with contacts between grains and with the walls (their sums over
// the series rows: ≈ 600 and 300 on the flat base, 1,750 and 700 on the 24 D wide one).
const std::vector<std::string> landed = {"initial.drop_height=0.65", "run.duration=3", "grains.mass_holdup=8",
                                         "geometry.angle_deg=12"};

//! The pair and wall contacts of a run's series.csv, summed over its rows.
std::pair<long, long> contacts_seen(const std::filesystem::path& run) {
  std::ifstream in(run / "series.csv");
  long pairs = 0, walls = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || !std::isdigit(static_cast<unsigned char>(line[0]))) continue;  // comments, header
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    REQUIRE(fields.size() == 7);
    pairs += std::stol(fields[5]), walls += std::stol(fields[6]);
  }
  return {pairs, walls};
}

//! Every per-grain array of `a` and `b` holds the same bytes.
void check_same_grains(const Grains& a, const Grains& b) {
  CHECK(a.id == b.id);
  CHECK(a.image_x == b.image_x);
  CHECK(a.image_y == b.image_y);
  const std::vector<double> Grains::*arrays[] = {&Grains::diameter, &Grains::x, &Grains::y, &Grains::z, &Grains::vx,
                                                 &Grains::vy, &Grains::vz, &Grains::wx, &Grains::wy, &Grains::wz,
                                                 &Grains::fx, &Grains::fy, &Grains::fz, &Grains::tx, &Grains::ty,
                                                 &Grains::tz, &Grains::x_start};
  for (std::size_t q = 0; q < std::size(arrays); ++q) {
    INFO("double array " << q << " of Grains");
    CHECK(a.*arrays[q] == b.*arrays[q]);
  }
}

//! Runs `c` with 1 and with `threads` threads and checks that every file is the same bytes, and
//! that the grains were in contact meanwhile (the order of the contact forces is what is at stake).
void check_thread_counts(const Config& c, int threads, const std::string& name) {
  const auto one = test::scratch_dir(name + "_1"), many = test::scratch_dir(name + "_many");
  {
    test::ThreadCount t(1);
    run_simulation(c, one.string(), {.progress = false});
  }
  {
    test::ThreadCount t(threads);
    run_simulation(c, many.string(), {.progress = false});
  }
  const auto a = test::tree_bytes(one), b = test::tree_bytes(many);
  CHECK(a.size() == 38);  // config, series, checkpoint, xdmf and its vertices, finished.txt, .lock, 31 snapshots
  CHECK(a == b);
  const auto [pairs, walls] = contacts_seen(one);
  INFO("contacts summed over the series rows: " << pairs << " between grains, " << walls << " with walls");
  CHECK(pairs > 100);
  CHECK(walls > 30);
}
}  // namespace

TEST_CASE("byte-identical output for 1 and 2 threads", "[determinism]") {
  for (const char* base : {"geometry.base=flat", "geometry.base=bumpy"}) {
    std::vector<std::string> o = landed;
    o.push_back(base);
    INFO(base);
    check_thread_counts(channel(o), 2, "threads");
  }
}

TEST_CASE("a settled start: the drop at rest on a level channel, then tilted, the same bytes for 1 and 2 threads", "[determinism][initial]") {
  for (const char* base : {"geometry.base=flat", "geometry.base=bumpy"}) {
    INFO(base);
    const Config c = channel({"initial.kind=settled", "grains.mass_holdup=2", "geometry.angle_deg=25", base});
    Config dropped_config = c;
    dropped_config.initial = InitialKind::drop;
    const Grains dropped = initial_grains(dropped_config), start = initial_grains(c);
    // The drop's grains, by id, the bumpy base's last, all at rest and none travelled yet.
    REQUIRE(start.size() == dropped.size());
    CHECK(start.mobile_count == dropped.mobile_count);
    CHECK(start.id == dropped.id);
    CHECK(start.diameter == dropped.diameter);
    double ke = 0, lowest = 1e9;
    for (std::size_t i = 0; i < start.mobile_count; ++i) {
      ke += 0.5 * grain_mass(start.diameter[i]) * (start.vx[i] * start.vx[i] + start.vy[i] * start.vy[i] + start.vz[i] * start.vz[i]);
      lowest = std::min(lowest, start.z[i]);
      CHECK(start.x_start[i] == start.x[i]);
    }
    CHECK(ke / start.mobile_count < rest_kinetic_energy);
    CHECK(lowest < base_surface(c) + 0.6);  // on the base or the bumps (the drop's lowest started 0.8 above them)
    const auto one = test::scratch_dir("settled_1"), two = test::scratch_dir("settled_2");
    {
      test::ThreadCount t(1);
      run_simulation(c, one.string(), {.progress = false});
    }
    {
      test::ThreadCount t(2);
      run_simulation(c, two.string(), {.progress = false});
    }
    CHECK(test::tree_bytes(one) == test::tree_bytes(two));
    const Snapshot first = read_snapshot((one / "snapshots" / "snap_000000.h5").string());
    CHECK(first.time == 0);
  }
}

TEST_CASE("byte-identical output for 1 and 3 threads when each thread has slabs of its own", "[determinism]") {
  // 24 D wide: 17 slabs between side walls (9 even, 8 odd: three threads take 3 / 3 / 3 even slabs
  // and the odd ones above them, 3 / 3 / 2), 16 when y is periodic (the last hands pairs to, and takes pairs from, the first
  // across the period); the grains in blocks of unequal sizes. The channel of the test above has 5.
  for (const char* walls : {"geometry.side_walls=true", "geometry.side_walls=false"}) {
    std::vector<std::string> o = landed;
    o.insert(o.end(), {"geometry.width=24", walls});
    INFO(walls);
    check_thread_counts(channel(o), 3, "wide_threads");
  }
}

TEST_CASE("the plain serial step gives the bytes of the threaded one, and each can resume the other", "[determinism]") {
  // The serial path puts every listed pair through the contact law in double precision, in plain
  // loops; the threaded one screens near pairs in single precision, batches them through the
  // vectorised law and schedules bands of slabs on 3 threads. Flat and bumpy bases, side walls and a
  // periodic y (17 and 16 slabs), with reorderings and list builds; then a run that switches path at
  // a checkpoint halfway.
  for (const char* extra : {"geometry.base=flat", "geometry.base=bumpy", "geometry.side_walls=false"}) {
    INFO(extra);
    std::vector<std::string> o = landed;
    o.insert(o.end(), {"geometry.width=24", "run.duration=2.5", extra});
    const Config c = channel(o);
    const auto threaded = test::scratch_dir("schedule_threaded"), serial = test::scratch_dir("schedule_serial"),
               switched = test::scratch_dir("schedule_switched");
    {
      test::ThreadCount t(3);
      run_simulation(c, threaded.string(), {.progress = false});
      run_simulation(c, switched.string(), {.progress = false, .stop_after_step = 12000});
    }
    run_simulation(c, serial.string(), {.progress = false, .serial_reference = true});
    run_simulation(c, switched.string(), {.resume = true, .progress = false, .serial_reference = true});
    const auto a = test::tree_bytes(threaded);
    CHECK(a == test::tree_bytes(serial));
    CHECK(a == test::tree_bytes(switched));
    const auto [pairs, walls] = contacts_seen(threaded);
    INFO("contacts summed over the series rows: " << pairs << " between grains, " << walls << " with walls");
    CHECK(pairs > 500);  // measured: 1,015, 1,369 and 995
    CHECK(walls > 50);   // 487, 72 (the side walls only, on the bumpy base) and 400
  }
}

TEST_CASE("the threads' shares of the work change no byte", "[determinism]") {
  // Lopsided shares, set anew every 2,000 steps (in between they follow the threads' speeds): the
  // bands of slabs and the blocks of grains in them move, and with them which thread integrates,
  // screens and gathers what.
  std::vector<std::string> o = landed;
  o.push_back("geometry.width=24");
  const Config c = channel(o);
  const std::vector<std::vector<double>> lopsided = {{0.8, 0.2}, {0.15, 0.85}, {0.5, 0.5}, {0.3, 0.7}};
  Grains one_thread;
  {
    test::ThreadCount t(1);
    Simulation sim(c, initial_grains(c));
    for (int s = 0; s < 20000; ++s) sim.step();
    one_thread = sim.grains();
  }
  test::ThreadCount t(2);
  Simulation sim(c, initial_grains(c));
  std::size_t contact_steps = 0;
  for (int s = 0; s < 20000; ++s) {
    if (s % 2000 == 0) {
      sim.set_work_shares(lopsided[static_cast<std::size_t>(s / 2000) % lopsided.size()]);
    }
    sim.step();
    contact_steps += sim.pair_contact_count();
  }
  CHECK(contact_steps > 30000);  // 57,186 measured
  check_same_grains(sim.grains(), one_thread);
}

TEST_CASE("steps taken many to a region give the bytes of steps taken one by one", "[determinism]") {
  // Runs of unequal lengths, with reorderings of the grains (every 700 steps) inside them; the
  // observer is called after every step, between steps, and reads the state there.
  std::vector<std::string> o = landed;
  o.insert(o.end(), {"geometry.width=24", "integration.sort_every=700"});
  const Config c = channel(o);
  constexpr int steps = 30000;
  Grains one_by_one;
  std::vector<std::size_t> contacts_one_by_one;
  {
    test::ThreadCount t(1);
    Simulation sim(c, initial_grains(c));
    for (int s = 0; s < steps; ++s) sim.step(), contacts_one_by_one.push_back(sim.pair_contact_count());
    one_by_one = sim.grains();
  }
  test::ThreadCount t(2);
  Simulation sim(c, initial_grains(c));
  std::vector<std::size_t> contacts;
  std::vector<std::int64_t> seen_at;
  const Simulation::StepObserver look = [&](const Simulation& s) {
    seen_at.push_back(s.step_index()), contacts.push_back(s.pair_contact_count());
  };
  for (const int run : {1, 2, 999, 3000, 1, 25997}) sim.advance(run, nullptr, look);
  REQUIRE(sim.step_index() == steps);
  REQUIRE(seen_at.size() == static_cast<std::size_t>(steps));
  for (int s = 0; s < steps; ++s) CHECK(seen_at[static_cast<std::size_t>(s)] == s + 1);
  CHECK(contacts == contacts_one_by_one);
  std::size_t contact_steps = 0;
  for (const std::size_t n : contacts) contact_steps += n;
  CHECK(contact_steps > 100000);  // 178,116 measured
  check_same_grains(sim.grains(), one_by_one);
}

TEST_CASE("the walls' force profile recorded inside a region is the one recorded after each step", "[determinism]") {
  // Inside advance the leader records a step's wall forces during the next step (from the walls'
  // own records; the grains are moving by then) and the last step's at the end; the fixed grains of
  // a bumpy base go through the same records.
  std::vector<std::string> o = landed;
  o.insert(o.end(), {"geometry.width=24", "geometry.base=bumpy", "integration.sort_every=700"});
  const Config c = channel(o);
  constexpr int steps = 20000;
  auto fresh = [&] { return WallForceProfile(c.width, c.wall_bin_width, c.wall_bin_height); };
  WallForceProfile step_by_step = fresh();
  {
    test::ThreadCount t(1);
    Simulation sim(c, initial_grains(c));
    bool fixed_grains_carried = true;
    double on_fixed_grains = 0;
    for (int s = 0; s < steps; ++s) {
      sim.step(), step_by_step.record(sim.walls());
      // The fixed grains' records carry the forces the grains hold at the end of the step.
      const Grains& g = sim.positions_and_forces();
      double from_grains = 0, from_records = 0;
      for (std::size_t i = g.mobile_count; i < g.size(); ++i) from_grains += g.fz[i];
      sim.walls().for_each_contact([&](const WallContact& contact) {
        if (contact.grain >= g.mobile_count) from_records += contact.force_on_wall.z();
      });
      fixed_grains_carried = fixed_grains_carried && from_records == from_grains;
      on_fixed_grains += from_grains;
    }
    CHECK(fixed_grains_carried);
    CHECK(on_fixed_grains < 0);  // the grains' weight, downwards
  }
  test::ThreadCount t(2);
  Simulation sim(c, initial_grains(c));
  WallForceProfile in_regions = fresh();
  for (const int run : {1, 2, 999, 3000, 1, 15997}) sim.advance(run, &in_regions);
  CHECK(in_regions.steps == steps);
  for (int w = 0; w < wall_count; ++w) {
    INFO("wall " << w);
    CHECK(in_regions.normal[w] == step_by_step.normal[w]);
    CHECK(in_regions.tangential[w] == step_by_step.tangential[w]);
    double pushed = 0;
    for (const double f : in_regions.normal[w]) pushed += std::abs(f);
    CHECK(pushed > 0);
  }
}

TEST_CASE("steps taken inside another parallel region (a team of one) give the same bytes", "[determinism]") {
  // The work shares are made for the threads a region would get; a nested region gets one thread,
  // which must then take all the work.
  std::vector<std::string> o = landed;
  o.push_back("run.duration=1");
  const Config c = channel(o);
  test::ThreadCount t(2);
  Simulation alone(c, initial_grains(c)), nested(c, initial_grains(c));
  for (int s = 0; s < 8000; ++s) alone.step();
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    for (int s = 0; s < 8000; ++s) nested.step();
  }
  check_same_grains(nested.grains(), alone.grains());
}

TEST_CASE("a run resumed from a checkpoint gives the bytes of one that never stopped", "[determinism]") {
  // Spatial sorts (at the first list build after each multiple of sort_every steps) at steps that
  // are not those of the checkpoints, or never: the resumed run must rebuild its list and reorder
  // its grains when the uninterrupted one does, not when it restarts. With a thin skin the list is
  // built every few tens of steps, so that the checkpoint at step 8000 falls after the window's
  // reordering (from step 7700): a resumed run that forgot it would reorder again.
  for (auto [walls, sorts, skin] :
       {std::tuple{"geometry.side_walls=true", "integration.sort_every=700", "integration.skin=0.3"},
        std::tuple{"geometry.side_walls=true", "integration.sort_every=700", "integration.skin=0.02"},
        std::tuple{"geometry.side_walls=false", "integration.sort_every=0", "integration.skin=0.3"}}) {
    // Landed grains (contacts, with their springs, at the checkpoints), checkpoints every 0.4.
    std::vector<std::string> o = landed;
    o.insert(o.end(), {walls, sorts, skin, "output.checkpoint_every=0.4"});
    const Config c = channel(o);
    const auto straight = test::scratch_dir("straight"), resumed = test::scratch_dir("resumed");
    run_simulation(c, straight.string(), {.progress = false});
    CHECK(contacts_seen(straight).first > 100);
    // Killed at step 11500, between checkpoints (t = 0.8, 1.2): resume goes back to t = 0.8.
    run_simulation(c, resumed.string(), {.progress = false, .stop_after_step = 11500});
    CHECK(test::tree_bytes(straight) != test::tree_bytes(resumed));
    {
      test::ThreadCount t(2);  // and a resumed run may use another thread count
      run_simulation(c, resumed.string(), {.resume = true, .progress = false});
    }
    INFO(walls << ", " << sorts << ", " << skin);
    CHECK(test::tree_bytes(straight) == test::tree_bytes(resumed));
  }
}

namespace {
//! Rewrites a file's root attribute engine_version, as an older or newer build would have written it.
void set_engine_version(const std::filesystem::path& path, std::int64_t version) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(file >= 0);
  const hid_t attr = H5Aopen(file, "engine_version", H5P_DEFAULT);
  REQUIRE(attr >= 0);
  CHECK(H5Awrite(attr, H5T_NATIVE_INT64, &version) >= 0);
  H5Aclose(attr), H5Fclose(file);
}
}  // namespace

TEST_CASE("a finished run can be extended with --resume and a longer duration", "[determinism]") {
  Config c = channel({});
  const auto straight = test::scratch_dir("long"), extended = test::scratch_dir("extended");
  run_simulation(c, straight.string(), {.progress = false});
  Config shorter = c;
  shorter.duration = 0.4;
  run_simulation(shorter, extended.string(), {.progress = false});
  // The metadata records the duration each part ran with; the physics written is the same.
  run_simulation(c, extended.string(), {.resume = true, .progress = false});
  for (int k = 0; k <= 6; ++k) {
    const auto name = fmt::format("snapshots/snap_{:06d}.h5", k);
    INFO(name);
    const Snapshot a = read_snapshot((straight / name).string()), b = read_snapshot((extended / name).string());
    CHECK(a.position == b.position);
    CHECK(a.velocity == b.velocity);
    CHECK(a.angular_velocity == b.angular_velocity);
    CHECK(a.wall_tangential[left_wall] == b.wall_tangential[left_wall]);
  }
  auto data_rows = [](const std::string& text) {
    std::string rows;
    std::stringstream ss(text);
    for (std::string line; std::getline(ss, line);)
      if (!line.empty() && line[0] != '#') rows += line + "\n";
    return rows;
  };
  CHECK(data_rows(test::file_bytes(straight / "series.csv")) == data_rows(test::file_bytes(extended / "series.csv")));
  CHECK(test::file_bytes(straight / "config.toml") == test::file_bytes(extended / "config.toml"));  // says the new duration
  CHECK_THAT(test::file_bytes(extended / "series.csv"), Catch::Matchers::Contains("with run.duration = 0.6, run.stop_when_averaged = false (it was 0.4, false)"));
  // A resume under another physics is refused.
  Config other = c;
  other.angle_deg = 22;
  CHECK_THROWS_WITH(run_simulation(other, extended.string(), {.resume = true, .progress = false}),
                    Catch::Matchers::Contains("another configuration"));
  // So is a resume by another engine version (the checkpoint's attribute rewritten), and the run is left as it was.
  set_engine_version(extended / "checkpoint.h5", engine_version + 1);
  const auto before = test::tree_bytes(extended);
  CHECK_THROWS_WITH(run_simulation(c, extended.string(), {.resume = true, .progress = false}),
                    Catch::Matchers::Contains(fmt::format("written by engine version {} (code {}), and this build is "
                                                          "engine version {}", engine_version + 1, code_commit(),
                                                          engine_version)));
  CHECK(test::tree_bytes(extended) == before);
}

TEST_CASE("a run that stopped can go on past its stop with --resume, the steps before it unchanged", "[determinism]") {
  // Grains dropped on a level base settle and the run ends as a stopped flow; resumed with
  // run.stop_when_averaged = false it goes on to its run.duration (to see that the pile stays at rest).
  const std::vector<std::string> pile = test::settling_pile({"averaging.latest_start=30"});
  const auto dir = test::scratch_dir("stopped_then_on");
  run_simulation(test::config_with(pile), dir.string(), {.progress = false});
  const std::string stopped = test::file_bytes(dir / "series.csv");
  REQUIRE_THAT(test::file_bytes(dir / "finished.txt"), Catch::Matchers::Contains("the flow stopped"));
  auto on = pile;
  on.push_back("run.stop_when_averaged=false");
  on.push_back("run.duration=30");
  run_simulation(test::config_with(on), dir.string(), {.resume = true, .progress = false});
  const std::string continued = test::file_bytes(dir / "series.csv");
  CHECK(continued.substr(0, stopped.size()) == stopped);
  CHECK_THAT(continued, Catch::Matchers::Contains("run.stop_when_averaged = false (it was 40, true)"));
  CHECK_THAT(test::file_bytes(dir / "finished.txt"), Catch::Matchers::Contains("t = 30 "));
  CHECK_THAT(test::file_bytes(dir / "config.toml"), Catch::Matchers::Contains("stop_when_averaged = false"));
}

TEST_CASE("the near skin changes no byte of the trajectory", "[determinism]") {
  // The screen visits only the pairs gathered as near, the walls only the grains gathered as near;
  // with near_skin = 0 both are gathered again at every step, which is a look at everything. Grains
  // dropped on the base (they land from t ≈ 1.4 on), between side walls and periodic across.
  for (const char* walls : {"geometry.side_walls=true", "geometry.side_walls=false"}) {
    std::vector<Grains> ends;
    std::vector<std::int64_t> pair_gatherings, wall_gatherings;
    std::size_t contact_steps = 0, wall_contact_steps = 0;  // contacts, summed over the steps
    for (const char* near : {"integration.near_skin=0", "integration.near_skin=0.05", "integration.near_skin=0.25"}) {
      const Config c = channel({near, walls, "grains.mass_holdup=8"});
      Simulation sim(c, initial_grains(c));
      for (int s = 0; s < 30000; ++s) {
        sim.step();
        contact_steps += sim.pair_contact_count();
        wall_contact_steps += sim.walls().contact_count(sim.positions_and_forces());
      }
      ends.push_back(sim.grains());
      pair_gatherings.push_back(sim.near_gathering_count());
      wall_gatherings.push_back(sim.walls().near_gatherings());
    }
    INFO(walls);
    CHECK(contact_steps > 100000);  // the three runs: some 3,000 pair collisions of ≈ 50 steps
    CHECK(wall_contact_steps > 30000);
    CHECK(pair_gatherings[0] > 29000);
    CHECK(pair_gatherings[0] > 5 * pair_gatherings[1]);
    CHECK(pair_gatherings[1] > pair_gatherings[2]);
    CHECK(wall_gatherings[0] > 29000);
    CHECK(wall_gatherings[0] > 5 * wall_gatherings[1]);
    CHECK(wall_gatherings[1] > wall_gatherings[2]);
    for (std::size_t r = 1; r < ends.size(); ++r) {
      INFO("near skin run " << r);
      check_same_grains(ends[r], ends[0]);
    }
  }
}

namespace {
//! Landed grains with online averages: the window starts at t = 1.3 at the latest (the pile is not
//! steady), blocks of 0.4 sampled every 0.02, the run ends when three are done (t = 2.5).
Config averaged(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> o = landed;
  o.insert(o.end(), {"averaging.sample_every=0.02", "averaging.block=0.4", "averaging.window=1.2",
                     "averaging.steady_interval=0.5", "averaging.latest_start=1.3", "run.stop_when_averaged=true",
                     "output.checkpoint_every=0.4"});
  o.insert(o.end(), extra.begin(), extra.end());
  return channel(o);
}
}  // namespace

TEST_CASE("the online averages are the same bytes for 1 and 2 threads", "[determinism][averaging]") {
  const Config c = averaged();
  const auto one = test::scratch_dir("averages_1"), two = test::scratch_dir("averages_2");
  {
    test::ThreadCount t(1);
    run_simulation(c, one.string(), {.progress = false});
  }
  {
    test::ThreadCount t(2);
    run_simulation(c, two.string(), {.progress = false});
  }
  REQUIRE(std::filesystem::exists(one / "averages.h5"));
  CHECK(test::file_bytes(one / "averages.h5") == test::file_bytes(two / "averages.h5"));
  CHECK(test::tree_bytes(one) == test::tree_bytes(two));
}

TEST_CASE("a run killed in the middle of a block and resumed writes the same averages", "[determinism][averaging]") {
  const Config c = averaged();
  const auto straight = test::scratch_dir("averages_straight"), resumed = test::scratch_dir("averages_resumed");
  run_simulation(c, straight.string(), {.progress = false});
  // Killed at t = 2.05: after the checkpoint at 2.0, inside the second block (1.7, 2.1], with the
  // first block written; the resume goes back to 2.0 with the open block's sums of (1.7, 2.0].
  run_simulation(c, resumed.string(), {.progress = false, .stop_after_step = 20500});
  CHECK(test::tree_bytes(straight) != test::tree_bytes(resumed));
  {
    test::ThreadCount t(2);
    run_simulation(c, resumed.string(), {.resume = true, .progress = false});
  }
  CHECK(test::file_bytes(straight / "averages.h5") == test::file_bytes(resumed / "averages.h5"));
  CHECK(test::tree_bytes(straight) == test::tree_bytes(resumed));
  // A finished run resumed again runs nothing and changes nothing.
  const auto before = test::tree_bytes(resumed);
  CHECK(run_simulation(c, resumed.string(), {.resume = true, .progress = false}) == 0);
  CHECK(test::tree_bytes(resumed) == before);
}

TEST_CASE("a run stopped on request between two snapshots resumes to the same bytes", "[determinism][averaging]") {
  // Killed inside the second block (1.7, 2.1], resumed from the checkpoint at t = 1.6 and stopped on
  // request at the end of its first stretch of steps, between snapshots: that checkpoint holds the
  // walls' forces since the last snapshot and the open block's sums.
  const Config c = averaged();
  const auto straight = test::scratch_dir("stop_straight"), stopped = test::scratch_dir("stop_resumed");
  run_simulation(c, straight.string(), {.progress = false});
  run_simulation(c, stopped.string(), {.progress = false, .stop_after_step = 18050});
  volatile std::sig_atomic_t stop = 1;
  const std::int64_t done = run_simulation(c, stopped.string(), {.resume = true, .progress = false, .stop_requested = &stop});
  INFO("steps before the stop: " << done);
  CHECK(done > 0);
  CHECK(done < 1000);  // a stop between snapshots (every 1,000 steps here)
  stop = 0;
  run_simulation(c, stopped.string(), {.resume = true, .progress = false});
  CHECK(test::tree_bytes(straight) == test::tree_bytes(stopped));
}

TEST_CASE("a run stopped on request at any kind of step and resumed on 2 threads gives the bytes of one that never stopped",
          "[determinism][averaging]") {
  // What a campaign does when it hands a freed core to a run still going: a stop on request (SIGTERM)
  // where the run is, a checkpoint, and a resume on more threads. The stops land on the first stretch,
  // a checkpoint step, the window's start (t = 1.3), a block's end (1.7), a plain stretch inside a
  // block, and the last stretch before the run's end (t = 2.5).
  const Config c = averaged();
  const auto straight = test::scratch_dir("regrow_straight");
  {
    test::ThreadCount t(1);
    run_simulation(c, straight.string(), {.progress = false});
  }
  const auto expected = test::tree_bytes(straight);
  for (const std::int64_t step : {1, 4000, 13000, 17000, 20550, 24900}) {
    const auto stopped = test::scratch_dir("regrow_" + std::to_string(step));
    {
      test::ThreadCount t(1);
      run_simulation(c, stopped.string(), {.progress = false, .stop_requested_at_step = step});
    }
    INFO("stopped on request at step " << step);
    CHECK_FALSE(std::filesystem::exists(stopped / "finished.txt"));
    {
      test::ThreadCount t(2);
      run_simulation(c, stopped.string(), {.resume = true, .progress = false});
    }
    CHECK(test::tree_bytes(stopped) == expected);
  }
}

namespace {
//! Fails the test (abort, with the step reached) when `steps` has not moved for `patience` seconds:
//! a stalled team of threads would otherwise hang the test suite.
class StallWatch {
 public:
  StallWatch(const std::atomic<std::int64_t>& steps, double patience)
      : watcher_([this, &steps, patience] {
          std::int64_t seen = -1;
          auto last_move = std::chrono::steady_clock::now();
          while (!done_.load()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            if (const std::int64_t now = steps.load(); now != seen) {
              seen = now, last_move = std::chrono::steady_clock::now();
            } else if (std::chrono::steady_clock::now() - last_move > std::chrono::duration<double>(patience)) {
              fmt::print(stderr, "the threads stalled: no step for {} s after step {}\n", patience, now);
              std::abort();
            }
          }
        }) {}
  ~StallWatch() { done_ = true, watcher_.join(); }

 private:
  std::atomic<bool> done_{false};
  std::thread watcher_;
};

//! A length in [1, longest] from `state` (a 64-bit LCG: the same lengths on every machine).
int next_length(std::uint64_t& state, int longest) {
  state = state * 6364136223846793005ULL + 1442695040888963407ULL;
  return 1 + static_cast<int>((state >> 33) % static_cast<std::uint64_t>(longest));
}
}  // namespace

TEST_CASE("thousands of regions of random lengths on 2 and 3 threads end, with the bytes of one thread", "[determinism][stress]") {
  // A region's start and end, and each wait inside, are where a lost wake-up would stall the team;
  // 3 threads on a 2-core machine sleep at most waits. Reorderings every 700 steps.
  std::vector<std::string> o = landed;
  o.insert(o.end(), {"geometry.width=24", "integration.sort_every=700"});
  const Config c = channel(o);
  constexpr std::int64_t steps = 20000;
  Grains one_thread;
  {
    test::ThreadCount t(1);
    Simulation sim(c, initial_grains(c));
    sim.advance(steps);
    one_thread = sim.grains();
  }
  for (const int threads : {2, 3}) {
    INFO(threads << " threads");
    test::ThreadCount t(threads);
    Simulation sim(c, initial_grains(c));
    std::atomic<std::int64_t> done{0};
    std::uint64_t lengths = 2026 + threads;
    long regions = 0;
    {
      const StallWatch watch(done, 60);
      while (sim.step_index() < steps) {
        sim.advance(std::min<std::int64_t>(next_length(lengths, 40), steps - sim.step_index()));
        done = sim.step_index(), ++regions;
      }
    }
    CHECK(regions > 900);
    check_same_grains(sim.grains(), one_thread);
  }
}

TEST_CASE("a run stopped on request twenty times and resumed on 2 or 3 threads gives the bytes of one that never stopped",
          "[determinism][stress]") {
  const Config c = averaged();
  const auto straight = test::scratch_dir("stops_straight");
  {
    test::ThreadCount t(1);
    run_simulation(c, straight.string(), {.progress = false});
  }
  const auto stopped = test::scratch_dir("stops_many");
  std::uint64_t lengths = 7;
  std::int64_t at = 0;
  int resumes = 0;
  std::atomic<std::int64_t> progress{0};
  const StallWatch watch(progress, 120);
  for (; resumes < 20 && !std::filesystem::exists(stopped / "finished.txt"); ++resumes) {
    test::ThreadCount t(2 + resumes % 2);
    at += next_length(lengths, 1200);
    run_simulation(c, stopped.string(), {.resume = resumes > 0, .progress = false, .stop_requested_at_step = at});
    progress = at;
  }
  CHECK(resumes == 20);
  {
    test::ThreadCount t(2);
    run_simulation(c, stopped.string(), {.resume = true, .progress = false});
  }
  CHECK(test::tree_bytes(stopped) == test::tree_bytes(straight));
}
