#include "app/run.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include "integrate/simulation.hpp"
#include "io/averages_file.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5_file.hpp"
#include "io/initial_state.hpp"
#include "io/provenance.hpp"
#include "io/series.hpp"
#include "io/snapshot.hpp"
#include "io/xdmf.hpp"
#include "walls/wall_force_profile.hpp"

namespace fs = std::filesystem;

namespace flatchute {
namespace {

//! The most steps run between two looks at the clock for the progress line (1,000 steps of the
//! paper's channel take 0.1–1 s on 2 cores).
constexpr std::int64_t steps_between_reports = 1000;

std::string snapshot_name(std::int64_t index) { return fmt::format("snapshots/snap_{:06d}.h5", index); }

void write_text_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw h5::Error(fmt::format("cannot write '{}'", tmp.string()));
  }
  fs::rename(tmp, path);
}

//! The XDMF sidecar lists every snapshot up to `step`: it follows from the schedule alone.
void update_xdmf(const fs::path& dir, const Config& c, std::int64_t step, std::size_t grains) {
  const std::int64_t every = c.steps_per(c.snapshot_every, "output.snapshot_every");
  std::vector<XdmfEntry> entries;
  for (std::int64_t k = 0; k * every <= step; ++k)
    entries.push_back({snapshot_name(k), static_cast<double>(k * every) * c.dt, grains});
  write_xdmf((dir / "snapshots.xdmf").string(), entries, {c.length, c.width, c.wall_bin_height, c.side_walls});
}

std::string duration_text(double seconds) {
  if (!(seconds >= 0) || seconds > 1e8) return "?";
  const auto s = static_cast<long>(seconds);
  if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60);
  if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

//! The averaging's part of the progress line: waiting, or k of n blocks since t.
std::string averaging_progress(const TimeAverages& a, const Config& c) {
  switch (a.state()) {
    case TimeAverages::State::waiting: return " averaging: waiting for the steady state";
    case TimeAverages::State::averaging:
      return fmt::format(" averaging: since t={:g}{}, {} of {} blocks", a.window_start(),
                         a.started_steady() ? " (steady)" : "", a.closed_blocks(),
                         std::lround(c.averaging.window / c.averaging.block));
    case TimeAverages::State::complete: return " averaging: complete";
    case TimeAverages::State::stopped: return " averaging: the flow stopped";
  }
  return "";
}

//! An exclusive lock on a run directory for the life of the run: a second flatchute-sim on the same
//! directory is refused (the lock goes with the process, also when it is killed).
class RunLock {
 public:
  explicit RunLock(const fs::path& path) : fd_(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0) throw ConfigError(fmt::format("cannot create the lock file '{}'", path.string()));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw ConfigError(fmt::format("'{}' is in use by another flatchute-sim (it holds the lock '{}'); wait for it to "
                                    "end, or stop it (SIGTERM checkpoints it)", path.parent_path().string(), path.string()));
    }
  }
  ~RunLock() { ::close(fd_); }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_;
};

//! The (time, kinetic energy) rows of series.csv from time `from` on: the trailing interval a resumed
//! run's steady-state test needs.
std::vector<std::pair<double, double>> series_energy(const fs::path& path, double from) {
  std::ifstream in(path);
  std::vector<std::pair<double, double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 's') continue;  // comments and the header
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1), c3 = line.find(',', c2 + 1);
    const double t = std::stod(line.substr(c1 + 1, c2 - c1 - 1));
    if (t >= from - 1e-9) rows.emplace_back(t, std::stod(line.substr(c2 + 1, c3 - c2 - 1)));
  }
  return rows;
}

//! The closed blocks of a resumed run: those of averages.h5 that the checkpoint counts (a block
//! written after the checkpoint is written again, identically).
std::vector<AverageBlock> closed_blocks(const fs::path& path, int count) {
  std::vector<AverageBlock> blocks;
  if (count == 0) return blocks;
  AveragesFile file = read_averages(path.string());
  if (static_cast<int>(file.blocks.size()) < count)
    throw h5::Error(fmt::format("'{}' holds {} blocks, the checkpoint {}: the run directory is damaged", path.string(),
                                file.blocks.size(), count));
  for (int b = 0; b < count; ++b) blocks.push_back(std::move(file.blocks[static_cast<std::size_t>(b)]));
  return blocks;
}

//! Stops the run at a non-finite position, velocity or force rather than write NaN (grains that
//! overlapped at the start, a time step too long for the contacts).
void refuse_non_finite(const Simulation& sim, const fs::path& checkpoint) {
  const Grains& g = sim.positions_and_forces();
  if (const auto bad = first_non_finite(g))
    throw std::runtime_error(fmt::format(
        "step {} (t = {}): grain id {} has a non-finite {} ({}); the run stops here without writing it. The last "
        "good state is the checkpoint '{}'{}", sim.step_index(), sim.time(), g.id[bad->grain], bad->quantity,
        bad->value, checkpoint.string(), fs::exists(checkpoint) ? "" : " (none written yet)"));
}

bool averaging_over(const TimeAverages& a) {
  return a.state() == TimeAverages::State::complete || a.state() == TimeAverages::State::stopped;
}

}  // namespace

std::int64_t run_simulation(const Config& c, const std::string& out_dir, const RunOptions& options) {
  const fs::path dir(out_dir);
  const fs::path checkpoint = dir / "checkpoint.h5", series_path = dir / "series.csv", averages_path = dir / "averages.h5";
  const bool has_run = fs::exists(checkpoint) || fs::exists(series_path);
  if (has_run && !options.resume)
    throw ConfigError(fmt::format("'{}' already holds a run; use --resume to continue it, or choose another --out",
                                  out_dir));
  const std::int64_t total = c.total_steps();
  const std::int64_t series_every = c.steps_per(c.series_every, "output.series_every");
  const std::int64_t snapshot_every = c.steps_per(c.snapshot_every, "output.snapshot_every");
  const std::int64_t checkpoint_every = c.steps_per(c.checkpoint_every, "output.checkpoint_every");
  if (total % snapshot_every != 0)
    throw ConfigError(fmt::format("config key 'run.duration' = {} is not allowed: it must be a multiple of "
                                  "output.snapshot_every = {}", c.duration, c.snapshot_every));
  // A new run builds its starting state before it creates anything: a bad grain file leaves no directory.
  const bool resuming = options.resume && fs::exists(checkpoint);
  std::unique_ptr<Simulation> sim = resuming ? nullptr : std::make_unique<Simulation>(c, initial_grains(c));
  fs::create_directories(dir);
  const RunLock lock(dir / ".lock");
  // The walls' forces of each stretch of steps between two outputs go to the next snapshot and to
  // the open block of the time averages.
  WallForceProfile stretch(c.width, c.wall_bin_width, c.wall_bin_height), snapshot_walls = stretch;
  TimeAverages averages(c);
  std::vector<AverageBlock> blocks;

  std::ofstream series;
  if (resuming) {
    Restart r = read_checkpoint(checkpoint.string(), c);
    sim = std::move(r.simulation);
    // Rows written after the checkpoint are dropped: the resumed run writes them again, identically.
    if (!fs::exists(series_path) || static_cast<std::int64_t>(fs::file_size(series_path)) < r.series_bytes)
      throw h5::Error(fmt::format("'{}' is shorter than the checkpoint says; the run directory is damaged",
                                  series_path.string()));
    fs::resize_file(series_path, static_cast<std::uintmax_t>(r.series_bytes));
    if (r.snapshot_walls) snapshot_walls = std::move(*r.snapshot_walls);
    if (averages.enabled()) {
      if (!r.averaging)
        throw ConfigError(fmt::format("{}: the checkpoint holds no time averages; resume with the config it was "
                                      "written with", checkpoint.string()));
      averages.restore(r.averaging->first, std::move(r.averaging->second));
      for (const auto& [t, ke] : series_energy(series_path, sim->time() - c.averaging.steady_interval))
        averages.observe_energy(t, ke);
      blocks = closed_blocks(averages_path, averages.closed_blocks());
    }
    series.open(series_path, std::ios::binary | std::ios::app);
    write_text_atomically(dir / "config.toml", to_toml(c));  // a longer run.duration is what the run now is
    if (options.progress)
      fmt::print(stderr, "resuming {} at step {} (t = {})\n", out_dir, sim->step_index(), sim->time());
  } else {
    if (has_run && options.progress)  // a crash before the first checkpoint: nothing to resume, start over
      fmt::print(stderr, "{} has no checkpoint yet: starting the run from the beginning\n", out_dir);
    fs::create_directories(dir / "snapshots");
    write_text_atomically(dir / "config.toml", to_toml(c));
    series.open(series_path, std::ios::binary | std::ios::trunc);
    const SeriesRow first_row = measure_series(*sim);
    // The header first (numpy.genfromtxt(names=True) reads it there), then the provenance comments.
    series << series_header() << provenance_comment("flatchute-series", c) << format_series_row(first_row);
    averages.observe_energy(first_row.time, first_row.kinetic_energy);
    sim->release_build_storage();
    write_snapshot((dir / snapshot_name(0)).string(), make_snapshot(*sim, snapshot_walls), c);
    update_xdmf(dir, c, 0, sim->grains().mobile_count);
  }

  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  double output_seconds = 0;
  auto last_report = started;
  const std::int64_t first = sim->step_index();
  auto finished = [&] { return sim->step_index() >= total || (c.stop_when_averaged && averaging_over(averages)); };
  if (finished() && options.progress)
    fmt::print(stderr, "{} is complete at t = {} (nothing to run; a longer run.duration extends a run that ran to "
                       "its duration)\n", out_dir, sim->time());
  if (!finished()) fs::remove(dir / "finished.txt");
  while (!finished()) {
    // The steps up to the next output (at most one chunk) in one go: one parallel region for all of them.
    const std::int64_t at = sim->step_index();
    // Every stretch ends on a multiple of one of these periods: a run stopped at the end of any stretch
    // and resumed there takes the same stretches, hence the same sums of the walls' forces.
    std::int64_t next = std::min({total, (at / series_every + 1) * series_every, (at / snapshot_every + 1) * snapshot_every,
                                  (at / steps_between_reports + 1) * steps_between_reports, averages.next_sample(at)});
    if (options.stop_after_step > at) next = std::min(next, options.stop_after_step);
    sim->advance(next - at, &stretch);
    refuse_non_finite(*sim, checkpoint);
    snapshot_walls.add(stretch);
    averages.add_walls(stretch);
    stretch.reset();
    const std::int64_t step = sim->step_index();
    const auto output_start = clock::now();
    if (step % series_every == 0) {
      const SeriesRow row = measure_series(*sim);
      series << format_series_row(row);
      averages.observe_energy(row.time, row.kinetic_energy);
    }
    if (averages.is_sample(step))
      if (auto closed = averages.sample(step, sim->grains())) {
        const double end = static_cast<double>(step) * c.dt;
        blocks.push_back({end - c.averaging.block, end, std::move(closed->second)});
        write_averages(averages_path.string(), c, averages, blocks);
      }
    const bool stop_now = c.stop_when_averaged && averaging_over(averages);
    if (step % snapshot_every == 0 || stop_now) {
      sim->release_build_storage();  // the writes below are the run's peak of memory
      if (step % snapshot_every == 0) {
        write_snapshot((dir / snapshot_name(step / snapshot_every)).string(), make_snapshot(*sim, snapshot_walls), c);
        snapshot_walls.reset();
        update_xdmf(dir, c, step, sim->grains().mobile_count);
      }
      if (step % checkpoint_every == 0 || step == total || stop_now) {
        series.flush();
        if (!series) throw h5::Error(fmt::format("cannot write '{}'", series_path.string()));
        write_checkpoint(checkpoint.string(), *sim, static_cast<std::int64_t>(fs::file_size(series_path)), &averages);
      }
    }
    if (stop_now && averages.state() == TimeAverages::State::stopped && blocks.empty())
      write_averages(averages_path.string(), c, averages, blocks);  // the file says the flow stopped
    const auto now = clock::now();
    output_seconds += std::chrono::duration<double>(now - output_start).count();
    if (step == options.stop_after_step) return step - first;
    if (options.stop_requested && *options.stop_requested && !finished()) {
      series.flush();
      if (!series) throw h5::Error(fmt::format("cannot write '{}'", series_path.string()));
      write_checkpoint(checkpoint.string(), *sim, static_cast<std::int64_t>(fs::file_size(series_path)), &averages,
                       &snapshot_walls);
      if (options.progress)
        fmt::print(stderr, "stopped on request at step {} (t = {}): checkpoint written; continue with --resume\n",
                   step, sim->time());
      return step - first;
    }
    if (options.progress && (now - last_report > std::chrono::duration<double>(options.progress_every) || finished())) {
      last_report = now;
      const double wall = std::chrono::duration<double>(now - started).count();
      const double rate = static_cast<double>(step - first) / std::max(wall, 1e-9);
      const SeriesRow row = measure_series(*sim);
      // One write per line: the lines of runs side by side do not interleave.
      fmt::print(stderr, "{}step {}/{} t={:.2f} ({:.1f}%) {:.0f} steps/s ETA {} KE={:.4g} mgD contacts={}{}\n",
                 options.label.empty() ? std::string() : "[" + options.label + "] ", step, total,
                 sim->time(), 100.0 * static_cast<double>(step) / static_cast<double>(total), rate,
                 duration_text(static_cast<double>(total - step) / rate), row.kinetic_energy, row.pair_contacts,
                 averages.enabled() ? averaging_progress(averages, c) : std::string());
    }
  }
  series.flush();
  write_text_atomically(dir / "finished.txt",
                        fmt::format("finished at t = {} sqrt(D/g) (step {}): {}\n", sim->time(), sim->step_index(),
                                    sim->step_index() >= total ? "run.duration reached"
                                    : averages.state() == TimeAverages::State::stopped
                                        ? "the flow stopped before its steady state"
                                        : "the averaging window is complete"));
  if (options.profile) {
    const StageTimes& t = sim->stage_times();
    const double wall = std::chrono::duration<double>(clock::now() - started).count();
    const double steps = static_cast<double>(sim->step_index() - first);
    const double n = static_cast<double>(sim->grains().mobile_count);
    fmt::print(stderr,
               "profile: {} steps of {} grains in {:.3f} s: {:.4g} particle-steps/s, {} list rebuilds, "
               "{} gatherings of near pairs, "
               "{:.2f} listed pairs, {:.2f} near pairs and {:.2f} contacts per grain\n"
               "  neighbour build {:6.1f} %\n  pair contacts   {:6.1f} %\n"
               "  walls           {:6.1f} %\n  integration     {:6.1f} %\n  output          {:6.1f} %\n",
               steps, n, wall, n * steps / wall, sim->rebuild_count(), sim->near_gathering_count(),
               static_cast<double>(sim->neighbours().pair_count()) / n, static_cast<double>(sim->near_pair_count()) / n,
               static_cast<double>(sim->pair_contact_count()) / n,
               100 * t.neighbours / wall, 100 * t.pairs / wall, 100 * t.walls / wall, 100 * t.integrate / wall, 100 * output_seconds / wall);
    auto listed = [](const std::vector<double>& shares) {
      std::string text;
      for (double s : shares) text += fmt::format("{}{:.3f}", text.empty() ? "" : " / ", s);
      return text;
    };
    const WorkShares& shares = sim->work_shares();
    fmt::print(stderr, "  threads' shares of the slabs (the grains follow them) {}\n", listed(shares.shares()));
    std::vector<double> busy;
    for (double seconds : shares.busy()) busy.push_back(seconds / (wall - output_seconds));
    fmt::print(stderr,
               "  threads' work in the stages the shares split, of the stepping time: {} (the rest: waits, list builds, "
               "reorderings)\n",
               listed(busy));
  }
  return sim->step_index() - first;
}

}  // namespace flatchute
