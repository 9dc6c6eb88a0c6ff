#pragma once
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>

#include "average/window_sums.hpp"
#include "core/config.hpp"
#include "core/grains.hpp"
#include "walls/wall_force_profile.hpp"

namespace flatchute {

//! \brief The run's time averages ([averaging], docs/analysis.md "Online averages"): when the window
//! starts, its blocks, and what each block holds.
//!
//! Every `averaging.sample_every` the grains' moments go into the open block; the walls' forces of
//! every step go in as well. The window starts at the first sample at which the kinetic energy has
//! passed the steady-state test over the trailing `averaging.steady_interval` (or at a given time, or
//! at `averaging.latest_start` at the latest, flagged not steady), and holds consecutive blocks of
//! `averaging.block` until `averaging.window` is covered. A block (t0, t1] holds the samples and the
//! steps after t0 up to t1. The run calls, in this order after each stretch of steps: add_walls(),
//! at a series row observe_energy(), then at a sample step sample() (which may close a block). Every
//! sample step is a series row (validate() asks sample_every to be a multiple of series_every).
class TimeAverages {
 public:
  enum class State { waiting, averaging, complete, stopped };

  explicit TimeAverages(const Config& c);

  bool enabled() const { return sample_every_ > 0; }
  State state() const { return state_; }
  //! The first sample step after `step` (the run stops there), or INT64_MAX when averaging is off or over.
  std::int64_t next_sample(std::int64_t step) const;
  bool is_sample(std::int64_t step) const { return enabled() && step % sample_every_ == 0; }

  //! The walls' forces of the steps since the last call, which ended at `step`.
  void add_walls(const WallForceProfile& stretch);
  //! At a sample step: starts the window when it is time, adds the grains to the open block, and
  //! returns the block it closes, if any (with its index).
  std::optional<std::pair<int, WindowSums>> sample(std::int64_t step, const Grains& g);
  //! A row of the time series (every row, in order; the trailing interval's rows are kept): its
  //! kinetic energy (mgD) and mean distance travelled along x (D).
  void observe_energy(double time, double kinetic_energy, double distance);

  // What the window is, for the files and the summary.
  double window_start() const { return window_start_; }
  bool started_steady() const { return started_steady_; }
  int closed_blocks() const { return closed_; }
  double block_length() const { return block_; }
  const WindowSums& open_block() const { return open_; }
  const GridYZ& grid() const { return grid_; }
  static const char* state_name(State s);
  //! The state of that name (`where`: the file it was read from, for the error).
  static State state_named(const std::string& name, const std::string& where);

  //! For checkpoints: the state as it is after the last call, and its restoration.
  struct Saved {
    State state = State::waiting;
    double window_start = 0;
    bool started_steady = false;
    int closed = 0;
  };
  Saved saved() const { return {state_, window_start_, started_steady_, closed_}; }
  void restore(const Saved& s, WindowSums open_block);

 private:
  bool steady_now(double time) const;
  bool stopped_now(double time) const;

  const Config config_;
  GridYZ grid_;
  std::int64_t sample_every_ = 0;
  double block_ = 0;
  State state_ = State::waiting;
  double window_start_ = 0;
  bool started_steady_ = false;
  int closed_ = 0;
  WindowSums open_;
  struct EnergyRow {
    double time, kinetic_energy, distance;
  };
  std::deque<EnergyRow> energy_;  //!< the series' rows over the trailing steady-state interval
};

}  // namespace flatchute
