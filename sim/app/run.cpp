#include "app/run.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstring>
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
#include "schedule/doorbell.hpp"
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
void update_xdmf(const fs::path& dir, const Config& c, std::int64_t step, const Grains& g) {
  const std::int64_t every = c.steps_per(c.snapshot_every, "output.snapshot_every");
  std::vector<XdmfEntry> entries;
  for (std::int64_t k = 0; k * every <= step; ++k)
    entries.push_back({snapshot_name(k), static_cast<double>(k * every) * c.dt});
  write_xdmf((dir / "snapshots.xdmf").string(), entries, {g.mobile_count, g.size() - g.mobile_count},
             {c.length, c.width, c.wall_bin_height, c.side_walls});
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
      throw RunInUse(fmt::format("'{}' is in use by another flatchute-sim (it holds the lock '{}'); wait for it to "
                                    "end, or stop it (SIGTERM checkpoints it)", path.parent_path().string(), path.string()));
    }
  }
  ~RunLock() { ::close(fd_); }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_;
};

//! The (time, kinetic energy, mean distance along x) rows of series.csv from time `from` on: the
//! trailing interval a resumed run's steady-state and rest tests need.
struct EnergyRow {
  double time, kinetic_energy, distance;
};

std::vector<EnergyRow> series_energy(const fs::path& path, double from) {
  std::ifstream in(path);
  std::vector<EnergyRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 's') continue;  // comments and the header
    // step,time,kinetic_energy,mean_vx,mean_distance_x,...
    std::size_t comma[5];
    comma[0] = line.find(',');
    for (int k = 1; k < 5; ++k) comma[k] = line.find(',', comma[k - 1] + 1);
    auto cell = [&](int k) { return std::stod(line.substr(comma[k - 1] + 1, comma[k] - comma[k - 1] - 1)); };
    const double t = cell(1);
    if (t >= from - 1e-9) rows.push_back({t, cell(2), cell(4)});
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

//! One call of run_simulation: the run directory's files, the simulation, its time averages and the
//! walls' forces between outputs, from the start (or the checkpoint) to the end (or a stop).
class RunLoop {
 public:
  RunLoop(const Config& c, const std::string& out_dir, const RunOptions& options)
      : c_(c), options_(options), dir_(out_dir), checkpoint_(dir_ / "checkpoint.h5"), series_path_(dir_ / "series.csv"),
        averages_path_(dir_ / "averages.h5"), total_(c.total_steps()),
        series_every_(c.steps_per(c.series_every, "output.series_every")),
        snapshot_every_(c.steps_per(c.snapshot_every, "output.snapshot_every")),
        checkpoint_every_(c.steps_per(c.checkpoint_every, "output.checkpoint_every")),
        stretch_(c.width, c.wall_bin_width, c.wall_bin_height), snapshot_walls_(stretch_), averages_(c) {
    if (total_ % snapshot_every_ != 0)
      throw ConfigError(fmt::format("config key 'run.duration' = {} is not allowed: it must be a multiple of "
                                    "output.snapshot_every = {}", c.duration, c.snapshot_every));
  }

  //! Opens the run: a new one builds its starting state before it creates anything (a bad grain file
  //! leaves no directory); a resumed one reads its checkpoint under the directory's lock.
  void open() {
    const bool has_run = fs::exists(checkpoint_) || fs::exists(series_path_);
    if (has_run && !options_.resume)
      throw ConfigError(fmt::format("'{}' already holds a run; use --resume to continue it, or choose another --out",
                                    dir_.string()));
    const bool resuming = options_.resume && fs::exists(checkpoint_);
    if (!resuming)
      sim_ = std::make_unique<Simulation>(c_, initial_grains(c_, [this] { return stop_was_requested(); }), schedule());
    fs::create_directories(dir_);
    lock_ = std::make_unique<RunLock>(dir_ / ".lock");
    if (resuming) {
      resume();
    } else {
      if (has_run && options_.progress)  // a crash before the first checkpoint: nothing to resume, start over
        fmt::print(stderr, "{} has no checkpoint yet: starting the run from the beginning\n", dir_.string());
      start();
    }
    first_ = sim_->step_index();
  }

  //! Steps to the end, or to a stop; returns the steps done.
  std::int64_t run() {
    started_ = last_report_ = clock::now();
    if (finished() && options_.progress)
      fmt::print(stderr, "{} is complete at t = {} (nothing to run; a longer run.duration extends a run that ran to "
                         "its duration)\n", dir_.string(), sim_->time());
    if (!finished()) {
      fs::remove(dir_ / "finished.txt");
      fs::remove(dir_ / "pile.h5");
    }
    while (!finished()) {
      const std::int64_t step = advance_stretch();
      const auto output_start = clock::now();
      write_outputs(step);
      const auto now = clock::now();
      output_seconds_ += std::chrono::duration<double>(now - output_start).count();
      if (step == options_.stop_after_step) return step - first_;
      const bool requested =
          stop_was_requested() || (options_.stop_requested_at_step >= 0 && step >= options_.stop_requested_at_step);
      if (requested && !finished()) return stop_on_request(step);
      if (now - last_report_ > std::chrono::duration<double>(options_.progress_every) || finished())
        report(now, step);
    }
    finish();
    if (options_.profile) print_profile();
    return sim_->step_index() - first_;
  }

 private:
  using clock = std::chrono::steady_clock;

  Schedule schedule() const { return options_.serial_reference ? Schedule::serial : Schedule::threaded; }
  bool stop_was_requested() const { return options_.stop_requested && *options_.stop_requested; }
  bool finished() const { return sim_->step_index() >= total_ || (c_.stop_when_averaged && averaging_over(averages_)); }

  void start() {
    fs::create_directories(dir_ / "snapshots");
    write_text_atomically(dir_ / "config.toml", to_toml(c_));
    series_.open(series_path_, std::ios::binary | std::ios::trunc);
    const SeriesRow first_row = measure_series(*sim_);
    // The header first (numpy.genfromtxt(names=True) reads it there), then the provenance comments.
    series_ << series_header() << provenance_comment("flatchute-series", c_) << format_series_row(first_row);
    averages_.observe_energy(first_row.time, first_row.kinetic_energy, first_row.mean_distance_x);
    sim_->release_build_storage();
    write_snapshot((dir_ / snapshot_name(0)).string(), make_snapshot(*sim_, snapshot_walls_), c_);
    update_xdmf(dir_, c_, 0, sim_->grains());
  }

  void resume() {
    Restart r = read_checkpoint(checkpoint_.string(), c_, schedule());
    sim_ = std::move(r.simulation);
    // Rows written after the checkpoint are dropped: the resumed run writes them again, identically.
    if (!fs::exists(series_path_) || static_cast<std::int64_t>(fs::file_size(series_path_)) < r.series_bytes)
      throw h5::Error(fmt::format("'{}' is shorter than the checkpoint says; the run directory is damaged",
                                  series_path_.string()));
    fs::resize_file(series_path_, static_cast<std::uintmax_t>(r.series_bytes));
    if (r.snapshot_walls) snapshot_walls_ = std::move(*r.snapshot_walls);
    if (averages_.enabled()) {
      if (!r.averaging)
        throw ConfigError(fmt::format("{}: the checkpoint holds no time averages; resume with the config it was "
                                      "written with", checkpoint_.string()));
      averages_.restore(r.averaging->first, std::move(r.averaging->second));
      for (const EnergyRow& row : series_energy(series_path_, sim_->time() - c_.averaging.steady_interval))
        averages_.observe_energy(row.time, row.kinetic_energy, row.distance);
      blocks_ = closed_blocks(averages_path_, averages_.closed_blocks());
    }
    series_.open(series_path_, std::ios::binary | std::ios::app);
    // A longer run.duration, or a run that goes on past its window or its stop, is what the run now is:
    // config.toml says so, and the series, whose header gave the old config, records from where on.
    write_text_atomically(dir_ / "config.toml", to_toml(c_));
    const Config before = parse_config(r.config_toml, {}, checkpoint_.string());
    if (before.duration != c_.duration || before.stop_when_averaged != c_.stop_when_averaged)
      series_ << fmt::format("# resumed at step {} (t = {}) with run.duration = {}, run.stop_when_averaged = {} "
                             "(it was {}, {})\n", sim_->step_index(), sim_->time(), c_.duration,
                             c_.stop_when_averaged, before.duration, before.stop_when_averaged);
    if (options_.progress)
      fmt::print(stderr, "resuming {} at step {} (t = {})\n", dir_.string(), sim_->step_index(), sim_->time());
  }

  //! The steps up to the next output (at most one chunk) in one go: one parallel region for all of
  //! them. Every stretch ends on a multiple of one of the outputs' periods: a run stopped at the end
  //! of any stretch and resumed there takes the same stretches, hence the same sums of the walls' forces.
  std::int64_t advance_stretch() {
    const std::int64_t at = sim_->step_index();
    std::int64_t next = std::min({total_, (at / series_every_ + 1) * series_every_, (at / snapshot_every_ + 1) * snapshot_every_,
                                  (at / steps_between_reports + 1) * steps_between_reports, averages_.next_sample(at)});
    if (options_.stop_after_step > at) next = std::min(next, options_.stop_after_step);
    sim_->advance(next - at, &stretch_);
    refuse_non_finite(*sim_, checkpoint_);
    snapshot_walls_.add(stretch_);
    averages_.add_walls(stretch_);
    stretch_.reset();
    return sim_->step_index();
  }

  void write_outputs(std::int64_t step) {
    if (step % series_every_ == 0) {
      const SeriesRow row = measure_series(*sim_);
      series_ << format_series_row(row);
      averages_.observe_energy(row.time, row.kinetic_energy, row.mean_distance_x);
    }
    if (averages_.is_sample(step))
      if (auto closed = averages_.sample(step, sim_->grains())) {
        const double end = static_cast<double>(step) * c_.dt;
        blocks_.push_back({end - c_.averaging.block, end, std::move(closed->second)});
        write_averages(averages_path_.string(), c_, averages_, blocks_);
      }
    const bool stop_now = c_.stop_when_averaged && averaging_over(averages_);
    const bool stopped_flow = stop_now && averages_.state() == TimeAverages::State::stopped;
    const bool on_snapshot = step % snapshot_every_ == 0;
    if (on_snapshot || stop_now) {
      sim_->release_build_storage();  // the writes below are the run's peak of memory
      if (on_snapshot) {
        write_snapshot((dir_ / snapshot_name(step / snapshot_every_)).string(), make_snapshot(*sim_, snapshot_walls_), c_);
        snapshot_walls_.reset();
        update_xdmf(dir_, c_, step, sim_->grains());
      } else if (stopped_flow) {
        // The pile the flow stopped as, kept with the run's results: snapshots of earlier sittings of a
        // campaign are not kept, and the analysis of a stopped run is of its pile.
        write_snapshot((dir_ / "pile.h5").string(), make_snapshot(*sim_, snapshot_walls_), c_);
      }
      if (step % checkpoint_every_ == 0 || step == total_ || stop_now)
        write_run_checkpoint(on_snapshot ? nullptr : &snapshot_walls_);
    }
    if (stopped_flow)
      write_averages(averages_path_.string(), c_, averages_, blocks_);  // the file says the flow stopped
  }

  //! The checkpoint, with the series flushed up to it (and, between snapshots, the walls' forces since the last).
  void write_run_checkpoint(const WallForceProfile* since_snapshot) {
    flush_series();
    write_checkpoint(checkpoint_.string(), *sim_, static_cast<std::int64_t>(fs::file_size(series_path_)), &averages_,
                     since_snapshot);
  }

  //! The series on disk up to the run's state, or an error naming the file (a full disk, an I/O error):
  //! the run then stops with its last good checkpoint, from which --resume rewrites the rows after it.
  void flush_series() {
    errno = 0;
    series_.flush();
    if (!series_)
      throw h5::Error(fmt::format("cannot write '{}' ({}): the run stops; its last good checkpoint is '{}'",
                                  series_path_.string(), errno ? std::strerror(errno) : "a full disk or an I/O error",
                                  checkpoint_.string()));
  }

  std::int64_t stop_on_request(std::int64_t step) {
    write_run_checkpoint(&snapshot_walls_);
    if (options_.progress)
      fmt::print(stderr, "stopped on request at step {} (t = {}): checkpoint written; continue with --resume\n", step,
                 sim_->time());
    if (options_.profile) print_profile();  // the time split of the steps done, as at a run's end
    return step - first_;
  }

  //! Every progress interval, quiet or not: the series on disk catches up with the run (a 51,500-grain
  //! run fills the stream's buffer only every ~50 time units), so campaign-status and whoever reads
  //! series.csv see where it is; then, unless quiet, the progress line.
  void report(clock::time_point now, std::int64_t step) {
    last_report_ = now;
    flush_series();
    if (!options_.progress) return;
    const double wall = std::chrono::duration<double>(now - started_).count();
    const double rate = static_cast<double>(step - first_) / std::max(wall, 1e-9);
    const SeriesRow row = measure_series(*sim_);
    // One write per line: the lines of runs side by side do not interleave.
    fmt::print(stderr, "{}step {}/{} t={:.2f} ({:.1f}%) {:.0f} steps/s ETA {} KE={:.4g} mgD contacts={}{}\n",
               options_.label.empty() ? std::string() : "[" + options_.label + "] ", step, total_, sim_->time(),
               100.0 * static_cast<double>(step) / static_cast<double>(total_), rate,
               duration_text(static_cast<double>(total_ - step) / rate), row.kinetic_energy, row.pair_contacts,
               averages_.enabled() ? averaging_progress(averages_, c_) : std::string());
  }

  void finish() {
    flush_series();
    write_text_atomically(dir_ / "finished.txt",
                          fmt::format("finished at t = {} sqrt(D/g) (step {}): {}\n", sim_->time(), sim_->step_index(),
                                      sim_->step_index() >= total_ ? "run.duration reached"
                                      : averages_.state() == TimeAverages::State::stopped
                                          ? "the flow stopped (at rest: kinetic energy below 1e-5 mgD and the grains' mean drift along x below 0.01 D over 20 time units)"
                                          : "the averaging window is complete"));
  }

  void print_profile() const {
    const StageTimes& t = sim_->stage_times();
    const double wall = std::chrono::duration<double>(clock::now() - started_).count();
    const double steps = static_cast<double>(sim_->step_index() - first_);
    const double n = static_cast<double>(sim_->grains().mobile_count);
    fmt::print(stderr,
               "profile: {} steps of {} grains in {:.3f} s: {:.4g} particle-steps/s, {} list rebuilds, "
               "{} gatherings of near pairs, "
               "{:.2f} listed pairs, {:.2f} near pairs and {:.2f} contacts per grain\n"
               "  neighbour build {:6.1f} %\n  pair contacts   {:6.1f} %\n"
               "  walls           {:6.1f} %\n  integration     {:6.1f} %\n  output          {:6.1f} %\n",
               steps, n, wall, n * steps / wall, sim_->rebuild_count(), sim_->near_gathering_count(),
               static_cast<double>(sim_->neighbours().pair_count()) / n, static_cast<double>(sim_->near_pair_count()) / n,
               static_cast<double>(sim_->pair_contact_count()) / n, 100 * t.neighbours / wall, 100 * t.pairs / wall,
               100 * t.walls / wall, 100 * t.integrate / wall, 100 * output_seconds_ / wall);
    auto listed = [](const std::vector<double>& shares) {
      std::string text;
      for (double s : shares) text += fmt::format("{}{:.3f}", text.empty() ? "" : " / ", s);
      return text;
    };
    const WorkShares& shares = sim_->work_shares();
    fmt::print(stderr, "  threads' shares of the slabs (the grains follow them) {}\n", listed(shares.shares()));
    std::vector<double> busy;
    for (double seconds : shares.busy()) busy.push_back(seconds / (wall - output_seconds_));
    fmt::print(stderr,
               "  threads' work in the stages the shares split, of the stepping time: {} (the rest: waits, list builds, "
               "reorderings)\n",
               listed(busy));
    fmt::print(stderr, "  waits woken by their {} ms slice, not by the thread they waited for (docs/reliability.md): {}\n",
               Doorbell::slice_ns / 1'000'000, sim_->unrung_wakeups());
  }

  const Config& c_;
  const RunOptions& options_;
  const fs::path dir_, checkpoint_, series_path_, averages_path_;
  const std::int64_t total_, series_every_, snapshot_every_, checkpoint_every_;
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<RunLock> lock_;
  // The walls' forces of each stretch of steps between two outputs go to the next snapshot and to
  // the open block of the time averages.
  WallForceProfile stretch_, snapshot_walls_;
  TimeAverages averages_;
  std::vector<AverageBlock> blocks_;
  std::ofstream series_;
  std::int64_t first_ = 0;
  clock::time_point started_, last_report_;
  double output_seconds_ = 0;
};

}  // namespace

std::int64_t run_simulation(const Config& c, const std::string& out_dir, const RunOptions& options) {
  RunLoop loop(c, out_dir, options);
  try {
    loop.open();
  } catch (const StoppedBeforeStart& stopped) {
    // As a stop between steps: exit 0, and the run goes on (here: from its start) when asked again.
    if (options.progress) fmt::print(stderr, "{}\n", stopped.what());
    return 0;
  }
  return loop.run();
}

}  // namespace flatchute
