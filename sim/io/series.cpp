#include "io/series.hpp"

#include <fmt/format.h>

#include "integrate/simulation.hpp"

namespace flatchute {

SeriesRow measure_series(const Simulation& sim) {
  const Grains& g = sim.grains();
  const double L = sim.channel().length;
  double ke = 0, vx = 0, dist = 0;
  for (std::size_t i = 0; i < g.mobile_count; ++i) {
    ke += 0.5 * grain_mass(g.diameter[i]) * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]);
    vx += g.vx[i];
    dist += g.x[i] + static_cast<double>(g.image_x[i]) * L - g.x_start[i];
  }
  const double n = g.mobile_count > 0 ? static_cast<double>(g.mobile_count) : 1.0;
  return {sim.step_index(), sim.time(), ke / n, vx / n, dist / n,
          static_cast<std::int64_t>(sim.pair_contact_count()),
          static_cast<std::int64_t>(sim.walls().contact_count(g))};
}

std::string series_header() {
  return "step,time,kinetic_energy,mean_vx,mean_distance_x,pair_contacts,wall_contacts\n"
         "# columns: step; time (sqrt(D/g)); kinetic_energy: mean translational kinetic energy per grain (mgD);\n"
         "#   mean_vx (sqrt(gD)); mean_distance_x: mean distance travelled along x (D); pair_contacts; wall_contacts\n";
}

std::string format_series_row(const SeriesRow& r) {
  return fmt::format("{},{},{:.17g},{:.17g},{:.17g},{},{}\n", r.step, r.time, r.kinetic_energy, r.mean_vx,
                     r.mean_distance_x, r.pair_contacts, r.wall_contacts);
}

}  // namespace flatchute
