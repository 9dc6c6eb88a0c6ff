#pragma once
#include <cstddef>

namespace flatchute {

//! Below this mean kinetic energy per grain a flow has stopped (mgD): the regime label of a run's
//! window or pile.
constexpr double stopped_kinetic_energy = 1e-3;

//! \brief A pile at rest (docs/analysis.md, "When a flow has stopped"): over the trailing rest interval
//! its mean kinetic energy per grain stays below 10⁻⁵ mgD (an RMS speed of 0.0045 sqrt(gD)) and its
//! grains' mean distance travelled along x grows by less than 0.01 D (no creep as a block). The run
//! ends there as a stopped flow.
constexpr double rest_kinetic_energy = 1e-5;  //!< mgD
constexpr double rest_drift = 0.01;           //!< D
constexpr double longest_rest_interval = 20;  //!< sqrt(D/g)

//! The rest interval: 20 time units, or the steady-state test's interval when that is shorter.
inline double rest_interval(double steady_interval) {
  return steady_interval < longest_rest_interval ? steady_interval : longest_rest_interval;
}

//! At rest at the last of `count` rows (times t, kinetic energies ke, mean distances x): the rows
//! reach back over `interval`, and those within it satisfy the rest conditions above.
bool at_rest(const double* t, const double* ke, const double* x, std::size_t count, double interval);

//! \brief The least-squares line through a stretch of the kinetic-energy series, and what the
//! steady-state test of docs/analysis.md makes of it.
struct EnergyTrend {
  double mean = 0;        //!< mean kinetic energy over the stretch (mgD)
  double intercept = 0, slope = 0;  //!< KE ≈ intercept + slope t (mgD, mgD per sqrt(D/g))
  double rms = 0;         //!< RMS residual about the line (mgD)
  double drift = 0;       //!< |slope| × the stretch's duration (mgD)
  //! Steady: the drift below twice the fluctuations about the line, or below 2 % of the mean.
  bool steady() const { return drift < 2 * rms || drift < 0.02 * mean; }
};

//! The trend of `count` rows (times t, kinetic energies ke); at least two rows.
EnergyTrend energy_trend(const double* t, const double* ke, std::size_t count);

//! Steady over a stretch: its trend is steady; each half drifts by less than twice its fluctuations or
//! 10 % of the stretch's mean; and the halves' means are within 10 % of it. A hump (a flow from rest
//! near θ_min rises for ~100 time units, then decays) has a flat line whose curvature counts as
//! fluctuation: its halves' drifts catch it; a drop's opening burst inflates a half's fluctuations:
//! the halves' means catch that. A steady flow's slow fluctuations (a few % over tens of time units)
//! pass. At least six rows.
bool steady_stretch(const double* t, const double* ke, std::size_t count);

}  // namespace flatchute
