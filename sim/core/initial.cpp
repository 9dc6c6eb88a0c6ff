#include "core/initial.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include "core/random.hpp"

namespace flatchute {
namespace {

double draw_diameter(const Config& c, std::uint64_t id) {
  double u[4];
  uniform4(c.seed, RandomPurpose::diameter, id, 0, u);
  return 1.0 - c.polydispersity + 2.0 * c.polydispersity * u[0];
}

}  // namespace

std::size_t most_grains() {
  constexpr double bytes_per_grain = 2048;
  double bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  rlimit space{};
  if (getrlimit(RLIMIT_AS, &space) == 0 && space.rlim_cur != RLIM_INFINITY)
    bytes = std::min(bytes, static_cast<double>(space.rlim_cur));
  return static_cast<std::size_t>(bytes / bytes_per_grain);
}

std::size_t grain_count_for_holdup(const Config& c) {
  const double target = c.mass_holdup * c.length * c.width;
  // ⟨d³⟩ = 1 + p² for d uniform in [1 − p, 1 + p].
  const double expected = target / (std::numbers::pi / 6 * (1 + c.polydispersity * c.polydispersity));
  if (expected < 0.5)
    throw ConfigError(fmt::format("config key 'grains.mass_holdup' = {} is too small: on a base of {} × {} D² it is "
                                  "{:.3g} grains, and a run needs at least one (H̃ ≥ {:.3g})", c.mass_holdup, c.length,
                                  c.width, expected, 0.5 * c.mass_holdup / expected));
  if (expected > static_cast<double>(most_grains()))
    throw ConfigError(fmt::format("config key 'grains.mass_holdup' = {} is too large: on a base of {} × {} D² it is "
                                  "about {:.3g} grains, and this machine's memory holds at most {} (about 2 kB a "
                                  "grain)", c.mass_holdup, c.length, c.width, expected, most_grains()));
  double volume = 0;
  for (std::size_t n = 0;; ++n) {
    const double d = draw_diameter(c, n);
    const double next = volume + std::numbers::pi / 6 * d * d * d;
    if (next >= target) return target - volume < next - target ? n : n + 1;
    volume = next;
  }
}

Grains drop_assembly(const Config& c) {
  const std::size_t n = grain_count_for_holdup(c);
  const double d_max = 1 + c.polydispersity;
  const double spacing = d_max + 2 * c.drop_jitter + 0.02;  // jittered neighbours never overlap
  const int nx = std::max(1, static_cast<int>(c.length / spacing));
  const double ax = c.length / nx;
  int ny;
  double ay, y0;
  if (c.side_walls) {
    const double margin = 0.5 * d_max + c.drop_jitter;  // grains start clear of the walls
    const double span = c.width - 2 * margin;
    ny = std::max(1, static_cast<int>(span / spacing) + 1);
    ay = ny > 1 ? span / (ny - 1) : 0.0;
    y0 = ny > 1 ? margin : 0.5 * c.width;
  } else {
    ny = std::max(1, static_cast<int>(c.width / spacing));
    ay = c.width / ny;
    y0 = 0.5 * ay;
  }
  if (c.side_walls && ny == 1 && c.width < 2 * (0.5 * d_max + c.drop_jitter))
    throw ConfigError(fmt::format("geometry.width = {} leaves no room for the dropped grains", c.width));
  Grains g;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t layer = k / (static_cast<std::size_t>(nx) * ny), in_layer = k % (static_cast<std::size_t>(nx) * ny);
    const int ix = static_cast<int>(in_layer % nx), iy = static_cast<int>(in_layer / nx);
    double jitter[4], velocity[4];
    uniform4(c.seed, RandomPurpose::position, k, 0, jitter);
    uniform4(c.seed, RandomPurpose::velocity, k, 0, velocity);
    auto centred = [](double u) { return 2 * u - 1; };
    const double px = (ix + 0.5) * ax + c.drop_jitter * centred(jitter[0]);
    const double py = y0 + iy * ay + c.drop_jitter * centred(jitter[1]);
    const double pz = base_surface(c) + c.drop_height + spacing * static_cast<double>(layer) + c.drop_jitter * centred(jitter[2]);
    g.add(static_cast<std::int64_t>(k), draw_diameter(c, k), std::fmod(px + c.length, c.length), py, pz,
          c.stream_velocity + c.drop_velocity * centred(velocity[0]), c.drop_velocity * centred(velocity[1]),
          c.drop_velocity * centred(velocity[2]));
  }
  g.mobile_count = g.size();
  return g;
}

BumpyLattice bumpy_lattice(BaseKind base) {
  switch (base) {
    case BaseKind::bumpy_sparse: return {1.0, 1.5};
    case BaseKind::bumpy_small: return {0.5, 0.5};
    default: return {1.0, 1.0};
  }
}

void add_bumpy_base(const Config& c, Grains& g) {
  const BumpyLattice lattice = bumpy_lattice(c.base);
  const double a = lattice.spacing, r = 0.5 * lattice.diameter, jitter = 0.05 * a;
  const int nx = std::max(1, static_cast<int>(std::round(c.length / a)));
  const double ax = c.length / nx;
  const double row = std::sqrt(3.0) / 2 * a;
  const double y_lo = c.side_walls ? r : 0.0, y_hi = c.side_walls ? c.width - r : c.width;
  const int rows = std::max(1, static_cast<int>((y_hi - y_lo) / row) + (c.side_walls ? 1 : 0));
  std::int64_t next_id = next_free_id(g);
  std::uint64_t k = 0;
  for (int rw = 0; rw < rows; ++rw)
    for (int i = 0; i < nx; ++i, ++k) {
      double u[4];
      uniform4(c.seed, RandomPurpose::base_grain, k, 0, u);
      const double px = std::fmod((i + 0.5 * (rw % 2)) * ax + jitter * (2 * u[0] - 1) + c.length, c.length);
      double py = y_lo + rw * row + jitter * (2 * u[1] - 1);
      py = c.side_walls ? std::clamp(py, r, c.width - r) : std::fmod(py + c.width, c.width);
      g.add(next_id++, lattice.diameter, px, py, 0.0);
    }
}

}  // namespace flatchute
