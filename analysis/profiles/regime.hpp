#pragma once
#include <string>
#include <vector>

#include "average/steady_state.hpp"
#include "profiles/flow_profiles.hpp"
#include "profiles/window.hpp"

namespace flatchute::analysis {

//! \brief The thresholds that turn the measures into a label (docs/analysis.md gives the reasons).
struct RegimeCriteria {
  double stopped_energy = stopped_kinetic_energy;  //!< mean kinetic energy per grain below this: stopped (mgD)
  double oscillation_cv = 0.10;  //!< kinetic-energy fluctuation about the window's trend / mean above this
  //! A roll mode counts when its block mean differs from zero at this two-sided confidence (Student's t
  //! with blocks − 1 degrees of freedom: 4.60 standard errors for 5 blocks, 3.25 for 10)
  double confidence = 0.99;
  //! ... and when it carries grains across by at least this over the window, |amplitude| × its length
  //! (D): a significant but slower circulation in a nearly arrested flow convects nothing
  double roll_transport = 1.0;
  double layering = 0.02;        //!< ν(z) amplitude of the bulk's layers above this: layered
  double layer_bottom = 2.5;     //!< the layering is measured above this height: the base orders the grains below (D)
};

//! \brief The transverse circulation of the x-averaged map: its roll mode, measured in each block.
//!
//! Side walls: the projection of (v̄_y, v̄_z) on one pair of counter-rotating rolls spanning the width
//! and the bulk's depth, of unit RMS speed, oriented as the paper's: up along both walls, down in the
//! centre. Periodic y: the dominant Fourier mode k of v̄_z across the width (k wavelengths: 2k rolls),
//! each block's amplitude projected on the window's phase.
struct RollMeasure {
  double amplitude = 0;  //!< the mode's amplitude over the window (sqrt(gD)); < 0: the reverse pair
  double error = 0;      //!< standard error of the blocks' amplitudes (sqrt(gD))
  int mode = 0;          //!< 1: the side walls' pair; k ≥ 1 with periodic y
  int blocks = 0;
  int blocks_same_sign = 0;   //!< blocks whose amplitude has the window's sign
  double threshold = 0;       //!< the standard errors |amplitude| must exceed (RegimeCriteria::confidence)
  double persistence = 0;     //!< mean correlation of the bulk maps of successive blocks
  bool present = false;       //!< beyond `threshold` errors and with the same sign in every block
};

//! \brief Grains ordered in planes through the bulk: the peak of ν(z) about its smooth profile at a
//! wavelength near one diameter, between `layer_bottom` and 1 D below the flow's height H_p.
struct LayeringMeasure {
  double amplitude = 0;   //!< amplitude of the peak (volume fraction)
  double error = 0;       //!< standard error of the blocks' amplitudes at the same wavelength
  double wavelength = 0;  //!< the spacing of the layers (D)
  bool present = false;
};

//! \brief The regime and the measures it was decided on.
struct Regime {
  std::string label;  //!< stopped | oscillating | convective | unidirectional-layered | unidirectional
  RollMeasure rolls;
  LayeringMeasure layers;
  bool oscillating = false;
};

RollMeasure measure_rolls(const FlowProfiles& all, const std::vector<FlowProfiles>& blocks, double window_length,
                          const Config& c,
                          const AnalysisOptions& o, const RegimeCriteria& criteria);
LayeringMeasure measure_layering(const FlowProfiles& all, const std::vector<FlowProfiles>& blocks,
                                 const RegimeCriteria& criteria);
//! Fluctuations of the kinetic energy about the window's trend, in every block, and oscillating about it.
bool oscillates(const TimeWindow& window, const RegimeCriteria& criteria);

Regime classify(const TimeWindow& window, const FlowProfiles& all, const std::vector<FlowProfiles>& blocks,
                const Config& c, const AnalysisOptions& o, const RegimeCriteria& criteria);

}  // namespace flatchute::analysis
