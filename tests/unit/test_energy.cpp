// Without dissipation (e = 1, mu = 0) the total energy is conserved over many collisions.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "helpers.hpp"
#include "integrate/simulation.hpp"
#include "io/initial_state.hpp"

using namespace flatchute;

namespace {

//! Kinetic (translation + rotation) + gravitational + elastic energy of the normal springs (mgD).
double total_energy(const Simulation& sim) {
  const Grains& g = sim.grains();
  const Channel& box = sim.channel();
  const double k_pair = sim.config().grain_grain.stiffness_normal, k_wall = sim.config().grain_wall.stiffness_normal;
  const Vec3 gravity = gravity_vector(sim.config());
  double e = 0;
  for (std::size_t i = 0; i < g.mobile_count; ++i) {
    const double m = grain_mass(g.diameter[i]);
    e += 0.5 * m * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]);
    e += 0.5 * grain_inertia(g.diameter[i]) * (g.wx[i] * g.wx[i] + g.wy[i] * g.wy[i] + g.wz[i] * g.wz[i]);
    e -= m * gravity.z() * g.z[i];
    const double r = 0.5 * g.diameter[i];
    const double side_gaps = box.periodic_y ? std::numeric_limits<double>::infinity() : std::min(g.y[i], box.width - g.y[i]);
    for (double gap : {g.z[i], side_gaps})
      if (gap < r) e += 0.5 * k_wall * (r - gap) * (r - gap);
    for (std::size_t j = i + 1; j < g.mobile_count; ++j) {
      const double dx = box.dx(g.x[j] - g.x[i]), dy = box.dy(g.y[j] - g.y[i]), dz = g.z[j] - g.z[i];
      const double overlap = r + 0.5 * g.diameter[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (overlap > 0) e += 0.5 * k_pair * overlap * overlap;
    }
  }
  return e;
}

}  // namespace

TEST_CASE("e = 1 and mu = 0: energy is conserved over many collisions", "[energy]") {
  // Between side walls, and periodic across: there the pairs across the period are handled by the
  // last of the 4 slabs (PairForces), and one left out would be energy lost.
  const char* walls = GENERATE("geometry.side_walls=true", "geometry.side_walls=false");
  INFO(walls);
  const Config c = test::config_with(
      {"geometry.angle_deg=0", "geometry.length=6", "geometry.width=6", "grains.mass_holdup=2",
       "contact.grain_grain.restitution_normal=1", "contact.grain_grain.restitution_tangential=1",
       "contact.grain_grain.friction=0", "contact.grain_wall.restitution_normal=1",
       "contact.grain_wall.restitution_tangential=1", "contact.grain_wall.friction=0",
       "initial.drop_velocity=1", "initial.drop_height=1", walls});
  Simulation sim(c, initial_grains(c));
  const double e0 = total_energy(sim);
  double worst = 0;
  std::int64_t collisions = 0;
  for (int s = 0; s < 50000; ++s) {
    sim.step();
    if (s % 500 == 0) {
      worst = std::max(worst, std::abs(total_energy(sim) - e0) / e0);
      collisions += static_cast<std::int64_t>(sim.pair_contact_count());
    }
  }
  INFO("grains " << sim.grains().size() << ", relative energy error " << worst);
  CHECK(collisions > 100);  // the grains did collide, many times
  CHECK(worst < 1e-4);
}

TEST_CASE("a grain's mass and moment of inertia are those of a uniform sphere of the mean grain's density",
          "[energy]") {
  CHECK(grain_mass(1.0) == 1.0);  // the reduced unit of mass
  for (const double d : {0.9, 1.0, 1.1, 2.0}) {
    const double r = 0.5 * d;
    CHECK(grain_mass(d) == Approx(std::pow(d, 3)));
    CHECK(grain_inertia(d) == Approx(0.4 * grain_mass(d) * r * r));
  }
}
