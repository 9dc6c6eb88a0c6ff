#pragma once
// Synthetic run directories with known answers, written through the engine's own writers.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <fmt/format.h>

#include "core/random.hpp"
#include "io/provenance.hpp"
#include "io/series.hpp"
#include "io/snapshot.hpp"
#include "unit/helpers.hpp"

namespace flatchute::test {

struct Velocity {
  double vx, vy, vz;
};
using VelocityField = std::function<Velocity(double y, double z, std::uint64_t grain, int snapshot)>;

//! Grains of diameter D on a cubic lattice of spacing D filling n_layers layers, shifted in y and z by a
//! stratified offset per snapshot (so that the time average is uniform: ν = π/6 between the ends),
//! or not shifted at all (`layered`: the layers stay put, ν(z) peaks at each layer).
struct SyntheticRun {
  Config config;
  int layers = 8;
  int snapshots = 16;
  bool layered = false;
  VelocityField velocity = [](double, double, std::uint64_t, int) { return Velocity{0, 0, 0}; };
  //! Optional wall forces per snapshot: fills s.wall_normal / s.wall_tangential.
  std::function<void(Snapshot&)> walls;
  std::function<double(double t)> kinetic_energy = [](double) { return 1.0; };

  void write(const std::filesystem::path& dir) const {
    std::filesystem::create_directories(dir / "snapshots");
    std::ofstream(dir / "config.toml") << to_toml(config);
    std::ofstream series(dir / "series.csv");
    series << series_header() << provenance_comment("flatchute-series", config);
    const double every = config.snapshot_every;
    for (int row = 0; row <= snapshots * 10; ++row) {
      const double t = row * every / 10;
      series << format_series_row({row, t, kinetic_energy(t), 1.0, t, 100, 10});
    }
    const int ny = static_cast<int>(std::floor(config.width - 1.0)) + 1, nx = static_cast<int>(config.length);
    for (int k = 0; k <= snapshots; ++k) {
      Snapshot s;
      s.step = k;
      s.time = k * every;
      s.config_toml = to_toml(config);
      const double oz = layered ? 0.5 : 0.5 + (k + 0.5) / snapshots, oy = layered ? 0.5 : 0.5 + ((7 * k) % snapshots + 0.5) / snapshots;
      std::uint64_t id = 0;
      for (int l = 0; l < layers; ++l)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i, ++id) {
            double y = oy + j;
            if (config.side_walls ? (y > config.width - 0.5) : false) continue;
            if (!config.side_walls) y = std::fmod(y, config.width);
            const double z = oz + l;
            const Velocity v = velocity(y, z, id, k);
            s.id.push_back(static_cast<std::int64_t>(id));
            s.diameter.push_back(1.0);
            s.position.insert(s.position.end(), {i + 0.5, y, z});
            s.velocity.insert(s.velocity.end(), {v.vx, v.vy, v.vz});
            s.angular_velocity.insert(s.angular_velocity.end(), {0, 0, 0});
          }
      s.wall_bin_width = config.wall_bin_width;
      s.wall_steps = k == 0 ? 0 : 1000;
      const std::size_t side = static_cast<std::size_t>(std::ceil(config.wall_bin_height / config.wall_bin_width));
      const std::size_t base = static_cast<std::size_t>(std::ceil(config.width / config.wall_bin_width));
      for (int w = 0; w < wall_count; ++w) {
        s.wall_normal[w].assign(3 * (w == base_wall ? base : side), 0.0);
        s.wall_tangential[w].assign(3 * (w == base_wall ? base : side), 0.0);
      }
      if (walls) walls(s);
      write_snapshot((dir / fmt::format("snapshots/snap_{:06d}.h5", k)).string(), s, config);
    }
  }
};

//! A uniform number in [-1, 1) addressed by (grain, snapshot, component).
inline double noise(std::uint64_t grain, int snapshot, int component) {
  double u[4];
  uniform4(99, RandomPurpose::velocity, grain, static_cast<std::uint64_t>(snapshot), u);
  return 2 * u[component] - 1;
}

}  // namespace flatchute::test
