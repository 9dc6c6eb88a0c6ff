#pragma once
#include <csignal>
#include <cstdint>
#include <string>

#include "core/config.hpp"

namespace flatchute {

//! \brief How to drive a run (not part of the physics: none of it changes a trajectory).
struct RunOptions {
  bool resume = false;                //!< continue from DIR/checkpoint.h5
  bool progress = true;               //!< progress lines on stderr
  double progress_every = 5;          //!< seconds between two progress lines
  std::string label = {};             //!< put before each progress line, "[label] " (runs side by side)
  std::int64_t stop_after_step = -1;  //!< stop there as if killed (tests of restart); -1: never
  bool profile = false;               //!< print the time split of the stages at the end
  bool serial_reference = false;      //!< step by the plain serial path (Schedule::serial): the same bytes, slower
  //! Checked between stretches of steps (at most 1,000): when it reads true, the run writes a checkpoint
  //! and returns, to be resumed later (flatchute-sim sets it on SIGTERM and SIGINT).
  const volatile std::sig_atomic_t* stop_requested = nullptr;
  //! As if stop_requested turned true in the stretch that ends at or after this step (tests of the
  //! stop's checkpoint at every kind of step); -1: never.
  std::int64_t stop_requested_at_step = -1;
};

//! \brief The run directory is another flatchute-sim's (it holds the directory's lock): nothing was
//! done to it. flatchute-sim exits 3, which tells a campaign to leave the run alone, not that it failed.
struct RunInUse : ConfigError {
  using ConfigError::ConfigError;
};

//! \brief Runs a simulation into `out_dir`: config.toml, series.csv, snapshots/snap_NNNNNN.h5 with
//! snapshots.xdmf, checkpoint.h5 (docs/snapshot-format.md). Refuses a directory that already holds
//! a run unless resuming. Returns the number of steps done in this call.
std::int64_t run_simulation(const Config& c, const std::string& out_dir, const RunOptions& options);

}  // namespace flatchute
