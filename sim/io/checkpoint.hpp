#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "average/time_averages.hpp"
#include "core/config.hpp"

namespace flatchute {

class Simulation;
enum class Schedule;

//! \brief Everything an exact restart needs: grains (with forces, wrap counts, start positions),
//! step, the tangential springs of every pair and wall contact, the positions the neighbour list was
//! built at, and how far the time series had got.
//! With the run's time averages (if any): their state and the open block's sums.
//! Written through a temporary file and a rename, so a crash never leaves a corrupt checkpoint.
//! With the walls' forces summed since the last snapshot (when the checkpoint falls between two), so that
//! a checkpoint may be taken at any step (a stop on a signal).
void write_checkpoint(const std::string& path, const Simulation& sim, std::int64_t series_bytes,
                      const TimeAverages* averages = nullptr, const WallForceProfile* snapshot_walls = nullptr);

struct Restart {
  std::unique_ptr<Simulation> simulation;
  std::int64_t series_bytes = 0;
  std::string config_toml;  //!< the configuration the checkpoint was written with
  std::optional<std::pair<TimeAverages::Saved, WindowSums>> averaging;  //!< the time averages' state, if any
  //! Adds the walls' forces since the last snapshot, if the checkpoint holds any, to `profile`.
  std::optional<WallForceProfile> snapshot_walls;
};
//! Restores a checkpoint under `config`, which must equal the stored one except for run.duration;
//! the simulation goes on with `schedule`.
Restart read_checkpoint(const std::string& path, const Config& config, Schedule schedule);

}  // namespace flatchute
