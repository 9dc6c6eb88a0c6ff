#pragma once
#include <cstdint>
#include <string>

namespace flatchute {

class Simulation;

//! \brief One row of the time series (series.csv): global measures of the flow at one step.
struct SeriesRow {
  std::int64_t step;
  double time;                 //!< sqrt(D/g)
  double kinetic_energy;       //!< mean translational kinetic energy per grain, ½ m |v|² (mgD)
  double mean_vx;              //!< mean velocity along the flow (sqrt(gD))
  double mean_distance_x;      //!< mean distance travelled along x since release (D)
  std::int64_t pair_contacts;  //!< grain–grain contacts
  std::int64_t wall_contacts;  //!< grain–wall contacts (base and side walls)
};

SeriesRow measure_series(const Simulation& sim);
std::string series_header();
std::string format_series_row(const SeriesRow& r);

}  // namespace flatchute
