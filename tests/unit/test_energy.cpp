// Without dissipation (e = 1, mu = 0) the total energy is conserved over many collisions.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "core/initial.hpp"
#include "helpers.hpp"
#include "integrate/simulation.hpp"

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

TEST_CASE("the integration pass starts the next forces aside, and the last ones predict the end-of-step velocity",
          "[energy]") {
  const Channel box{6.0, 6.0, false};
  Grains g;
  g.add(0, 1.0, 1, 2, 3, 0.5, -0.25, 1.0, 2.0, 0.0, -1.0);
  g.add(1, 1.1, 3, 2, 3, -1.0, 0.5, 0.0, 0.0, 3.0, 0.0);
  g.add(2, 0.9, 5, 2, 0.4);  // a fixed grain of a bumpy base
  g.mobile_count = 2;
  const VelocityVerlet pass{1e-3, Vec3(0.3, 0.0, -0.9)};
  LastForces next;
  pass.start_first_evaluation(g, next);
  // The forces of an evaluation: gravity and some contacts.
  const std::vector<double> force_x{4.0, -7.0, 2.0}, torque_z{-0.5, 0.25, 0.0};
  g.fx = force_x, g.tz = torque_z;
  const Grains before = g;
  const std::vector<double> x0 = g.x, y0 = g.y, z0 = g.z;
  pass.advance(g, box, true, next, ReferencePositions{x0.data(), y0.data(), z0.data()}, Team{0, 1, nullptr});
  // The grains' forces are left for the predictions; the next ones start as gravity alone.
  CHECK(g.fx == force_x);
  CHECK(g.tz == torque_z);
  for (std::size_t i = 0; i < 2; ++i) {
    const double m = grain_mass(g.diameter[i]);
    CHECK(next.fx[i] == m * 0.3);
    CHECK(next.fz[i] == m * -0.9);
    CHECK(next.tz[i] == 0.0);
  }
  CHECK(next.fx[2] == 0.0);  // a fixed grain collects the contacts only
  for (std::size_t i = 0; i < 2; ++i) {
    // Two half kicks by the same forces (the closing one of the last step, the opening one of this).
    const double kick = 0.5e-3 / grain_mass(g.diameter[i]), spin_kick = 0.5e-3 / grain_inertia(g.diameter[i]);
    CHECK(g.vx[i] == (before.vx[i] + force_x[i] * kick) + force_x[i] * kick);
    CHECK(g.wz[i] == (before.wz[i] + torque_z[i] * spin_kick) + torque_z[i] * spin_kick);
    // The prediction is the closing half kick the step would end with, were the forces the same.
    Grains closed = g;
    pass.close_step(closed);
    CHECK(predicted_velocity(g.vx[i], g.fx[i], kick) == closed.vx[i]);
    CHECK(predicted_velocity(g.wz[i], g.tz[i], spin_kick) == closed.wz[i]);
  }
  next.swap_with(g);
  CHECK(next.fx == force_x);
  CHECK(g.fx[0] == grain_mass(g.diameter[0]) * 0.3);
}
