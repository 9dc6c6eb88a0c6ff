#pragma once
#include <string>
#include <vector>

#include "profiles/flow_profiles.hpp"
#include "profiles/window.hpp"

namespace flatchute::analysis {

//! \brief The measured criteria that label a run's regime (docs/analysis.md explains each threshold).
struct RegimeCriteria {
  double stopped_energy = 1e-3;  //!< mean kinetic energy per grain below this: stopped (mgD)
  double oscillation_cv = 0.10;  //!< kinetic-energy standard deviation / mean above this: oscillating
  double roll_ratio = 5.0;       //!< transverse circulation over its noise above this: convective
  double layering = 0.02;        //!< amplitude of the ν(z) layering above this: layered
};

//! \brief The regime and the numbers it was decided on.
struct Regime {
  std::string label;  //!< stopped | oscillating | convective | unidirectional-layered | unidirectional
  double kinetic_energy = 0, kinetic_energy_cv = 0;
  double roll_strength = 0;  //!< mean |(v_y, v_z)| over the bulk (sqrt(gD))
  double roll_noise = 0;     //!< its standard error from the blocks (sqrt(gD))
  double vorticity_left = 0, vorticity_right = 0;  //!< mean ω_x over each half of the bulk (sqrt(g/D))
  bool counter_rotating = false;
  double layering = 0;       //!< amplitude of ν(z) about its ±1D running mean in the bulk
};

Regime classify(const TimeWindow& window, const FlowProfiles& all, const std::vector<FlowProfiles>& blocks,
                const Config& c, const AnalysisOptions& o, const RegimeCriteria& criteria);

}  // namespace flatchute::analysis
