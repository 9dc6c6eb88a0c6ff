#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/walls.hpp"

namespace flatchute {

class Simulation;
struct WallForceProfile;

//! \brief One snapshot as stored on disk (docs/snapshot-format.md): the grains at one instant and
//! the wall forces averaged over the interval that ends there. The one reader and writer of the format.
struct Snapshot {
  std::int64_t step = 0;
  double time = 0;
  std::string config_toml;  //!< the run's resolved configuration
  std::vector<std::int64_t> id;
  std::vector<double> diameter;
  std::vector<double> position, velocity, angular_velocity;  //!< N × 3, row-major
  // Fixed grains of a bumpy base (empty on a flat base).
  std::vector<double> base_grain_diameter, base_grain_position;
  // Wall forces: mean force of the grains on each wall per bin over `wall_steps` steps (mg), N_bins × 3.
  double wall_bin_width = 0;
  std::int64_t wall_steps = 0;
  std::array<std::vector<double>, wall_count> wall_normal, wall_tangential;

  std::size_t grain_count() const { return id.size(); }
};

Snapshot make_snapshot(const Simulation& sim, const WallForceProfile& walls);
void write_snapshot(const std::string& path, const Snapshot& s, const Config& c);
//! Throws h5::Error naming the file and what is missing or inconsistent.
Snapshot read_snapshot(const std::string& path);

//! Name of a wall's group in the file: "base", "left" (y = 0), "right" (y = W).
const char* wall_name(int wall);

}  // namespace flatchute
