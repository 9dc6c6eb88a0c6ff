#pragma once
#include <string>
#include <vector>

#include "core/config.hpp"

namespace flatchute::analysis {

//! \brief The time series of a run (series.csv), one vector per column.
struct Series {
  std::vector<double> time, kinetic_energy, mean_vx, distance;
  std::vector<double> pair_contacts, wall_contacts;
};

//! \brief What a run directory holds (docs/snapshot-format.md), opened and checked.
struct RunData {
  std::string dir;
  Config config;
  Series series;
  std::vector<std::string> snapshots;  //!< paths, in time order; a stopped flow's pile.h5 last
  std::vector<double> snapshot_times;  //!< sqrt(D/g)
};

//! Throws std::runtime_error naming the run directory and what is missing.
RunData open_run(const std::string& dir);
Series read_series(const std::string& path);

}  // namespace flatchute::analysis
