#pragma once
#include <optional>
#include <string>

#include "io/table.hpp"
#include "io/window_file.hpp"
#include "profiles/flow_profiles.hpp"
#include "profiles/regime.hpp"

namespace flatchute::analysis {

//! Where the window's sums come from: the run's online averages (averages.h5) when it has them, or its snapshots.
enum class AverageSource { automatic, averages, snapshots };

struct AnalyzeOptions {
  AnalysisOptions profiles;
  AverageSource source = AverageSource::automatic;
  RegimeCriteria criteria;
  double window = 500;  //!< length of the averaging window at the end of the run (sqrt(D/g))
  double from = -1;     //!< start of the window instead (sqrt(D/g)); -1: use `window`
  int blocks = 5;       //!< blocks of snapshots for the error bars (averages.h5 has its own)
  bool with_last = false;  //!< the run's last snapshot (a stopped run's pile) whatever its interval
};

//! \brief Everything flatchute-analyze writes for one run (docs/analysis.md).
struct RunAnalysis {
  Table profile_z, profile_y, map_yz, wall_z, energy;
  Summary summary;
  std::string provenance;
  Config config;
  //! The window's sums when they came from snapshots (written as window.h5), none from averages.h5.
  std::optional<WindowFile> window_sums;
};

RunAnalysis analyse_run(const std::string& run_dir, const AnalyzeOptions& options);
//! Writes profile_z.csv, profile_y.csv, map_yz.csv, wall_z.csv, energy.csv and summary.csv into `out_dir`,
//! and window.h5 when the sums came from snapshots (no older window.h5 is left there otherwise).
void write_run_analysis(const std::string& out_dir, const RunAnalysis& a);

}  // namespace flatchute::analysis
