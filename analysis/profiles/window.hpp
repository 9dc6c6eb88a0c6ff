#pragma once
#include <array>
#include <string>
#include <vector>

#include "cg/fields.hpp"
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
  std::vector<std::size_t> snapshots;  //!< indices into RunData::snapshots whose wall interval lies inside
};

TimeWindow choose_window(const RunData& run, double length, double from = -1);

//! Standard error of the mean of the finite entries of v (NaN with fewer than two).
double standard_error(const std::vector<double>& v);

//! Mean and block-averaged standard error of v over `blocks` consecutive blocks.
std::pair<double, double> block_mean(const std::vector<double>& v, int blocks);

//! \brief Everything a set of snapshots adds up to: the moment sums of all grains and of the basal
//! layer (centres below z_basal), and the wall forces weighted by the steps they were averaged over.
struct WindowSums {
  MomentSums all, basal;
  std::array<std::vector<double>, 3> wall_normal, wall_tangential;  //!< Σ mean force × steps (mg)
  double wall_steps = 0;
  double wall_bin_width = 0;

  WindowSums(const GridYZ& grid, double length);
  void add(const Snapshot& s, double z_basal);
  void merge(const WindowSums& o);
  //! Mean force of the grains on wall w, bin b, component a (mg).
  double wall_mean(bool normal, int w, std::size_t b, int a) const;
  std::size_t wall_bins(int w) const { return wall_normal[w].size() / 3; }
};

}  // namespace flatchute::analysis
