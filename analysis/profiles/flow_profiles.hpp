#pragma once
#include <map>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "profiles/window.hpp"

namespace flatchute::analysis {

//! Choices of the analysis that the paper states (docs/analysis.md gives the reasons).
struct AnalysisOptions {
  double cell = 0.25;          //!< grid spacing in y and z (D)
  double height = 40.0;        //!< top of the grid (D)
  double z0 = 1.5;             //!< top of the rolling layer / sliding-velocity height (D)
  double z_basal = 1.0;        //!< grains with centres below are the basal (rolling) layer (D)
  double i_top = 6.5;          //!< ⟨I⟩ is averaged over z0 < z < i_top (D)
  double centre_fraction = 1.0 / 3.0;  //!< v_x(z) "in the central part": the middle third of the width
  double dense = 0.05;         //!< cells with ν below this are not part of the flow (gradients, H_v)
  double hydrostatic_floor = 0.2;  //!< the H_p fit stops where P falls below this fraction of P(z0)
};

//! \brief The fields and profiles of one window (or one block of it): Paper, sections "Steady
//! states" and "Viscoplastic rheology". Profiles are tables; scalars a name → value map.
struct FlowProfiles {
  std::vector<double> z, y;  //!< cell centres (D)
  // z profiles (averaged over y and x)
  std::vector<double> nu_z, nu_z_smooth, vx_z, vx_z_centre, temperature_z, pressure, pressure_normalised,
      strain_rate, strain_rate_deviator, inertial_number;
  // side walls, per wall bin
  std::vector<double> wall_z, wall_friction, wall_normal_stress, wall_tangential_stress;
  // y profiles
  std::vector<double> vx_y, temperature_base_y, base_y, base_pressure;
  // (y, z) maps, index k * ny + j
  std::vector<double> map_nu, map_vx, map_vy, map_vz, map_temperature;
  std::map<std::string, double> scalars;
};

FlowProfiles derive_profiles(const WindowSums& sums, const Config& c, const AnalysisOptions& o);

//! |a| = sqrt(½ Σ a_ij²) of the strain-rate tensor γ̇_ij = ∂_i v_j + ∂_j v_i of a flow averaged over
//! x, from its five gradients; `deviator` gives the norm of a − (tr a / 3) I instead.
double strain_rate_norm(double dy_vx, double dz_vx, double dy_vy, double dz_vz, double yz, bool deviator);

}  // namespace flatchute::analysis
