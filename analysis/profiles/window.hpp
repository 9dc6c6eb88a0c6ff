#pragma once
#include <array>
#include <string>
#include <vector>

#include "average/window_sums.hpp"
#include "io/snapshot.hpp"
#include "io/run_data.hpp"

namespace flatchute::analysis {

//! \brief The averaging window and the steady-state test on the kinetic energy.
//!
//! The window is the last `length` time units of the run (the paper: 500 sqrt(D/g) in steady state),
//! or [from, end] when `from` is given. The flow is called steady when the drift of the kinetic
//! energy over the window (least-squares slope × window length) is below twice its fluctuations
//! about that linear trend (RMS residual), or below 2 % of its mean (docs/analysis.md).
struct TimeWindow {
  double start = 0, end = 0;
  bool steady = false;
  double kinetic_energy = 0, kinetic_energy_error = 0;  //!< window mean and block-averaged error (mgD)
  double kinetic_energy_cv = 0;   //!< RMS fluctuation about the linear trend / mean over the window
  double drift = 0;               //!< |slope| × length (mgD)
  //! RMS fluctuation about the window's linear trend / mean, in each of `blocks` blocks of the window
  std::vector<double> block_fluctuation;
  int trend_crossings = 0;        //!< times the kinetic energy crosses the window's linear trend
  std::vector<std::size_t> snapshots;  //!< indices into RunData::snapshots whose wall interval lies inside
};

//! The window and its snapshots: those whose wall interval (the snapshot_every before them) lies
//! inside it; `with_last`: the run's last snapshot too, whatever its interval (a stopped run's pile,
//! pile.h5, at the end of a rest interval shorter than snapshot_every).
TimeWindow choose_window(const RunData& run, double length, double from = -1, int blocks = 5, bool with_last = false);
//! The kinetic-energy part of a window [start, end] given by the run's time averages (no snapshots).
TimeWindow energy_window(const RunData& run, double start, double end, int blocks);

//! Standard error of the mean of the finite entries of v (NaN with fewer than two).
double standard_error(const std::vector<double>& v);

//! Mean and block-averaged standard error of v over `blocks` consecutive blocks.
std::pair<double, double> block_mean(const std::vector<double>& v, int blocks);

//! Adds one snapshot: its grains as one sampled instant, its wall forces (the means over the
//! interval that ends at it) weighted by that interval's steps.
void add_snapshot(WindowSums& sums, const Snapshot& s);

}  // namespace flatchute::analysis
