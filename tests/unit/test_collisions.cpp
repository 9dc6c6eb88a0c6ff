// Binary collisions through the engine's time step, against the damped-oscillator answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "contact/pair_law.hpp"
#include "helpers.hpp"
#include "integrate/simulation.hpp"

using namespace flatchute;

namespace {

struct CollisionResult {
  double touching_time = 0;
  int contacts_seen = 0;
};

//! Steps until the bodies have touched and separated again; reports how long they touched.
template <class Touching>
CollisionResult collide(Simulation& sim, Touching touching, int max_steps = 200000) {
  CollisionResult r;
  bool was = false;
  for (int s = 0; s < max_steps; ++s) {
    sim.step();
    const bool now = touching(sim);
    if (now) r.touching_time += sim.config().dt;
    if (was && !now) {
      ++r.contacts_seen;
      break;
    }
    was = now;
  }
  return r;
}

bool pair_touching(const Simulation& s) { return s.pair_contact_count() > 0; }
bool base_touching(const Simulation& s) { return s.walls().contact_count(s.grains()) > 0; }

}  // namespace

TEST_CASE("head-on grain-grain collision restitutes e_n and lasts pi/omega", "[collision]") {
  const Config c = test::free_space({"integration.dt=2e-5"});
  Simulation sim(c, test::grains_of({{1.0, 4.4, 5, 5, 0.5, 0, 0}, {1.0, 5.6, 5, 5, -0.5, 0, 0}}));
  const auto r = collide(sim, pair_touching);
  REQUIRE(r.contacts_seen == 1);
  const auto& g = sim.grains();
  const double e = -(g.vx[0] - g.vx[1]) / (0.5 - -0.5);
  CHECK(e == Approx(c.grain_grain.restitution_normal).margin(1e-3));
  CHECK(r.touching_time == Approx(contact_duration(c.grain_grain, 0.5)).margin(2 * c.dt));
  // Momentum is conserved exactly in a head-on collision of equal grains.
  CHECK(g.vx[0] + g.vx[1] == Approx(0.0).margin(1e-12));
  CHECK(std::abs(g.vy[0]) + std::abs(g.vz[0]) + std::abs(g.wz[0]) == Approx(0.0).margin(1e-14));
}

TEST_CASE("head-on collision of unequal grains uses the effective mass", "[collision]") {
  const Config c = test::free_space({"integration.dt=2e-5", "grains.polydispersity=0.2"});
  Simulation sim(c, test::grains_of({{0.8, 4.4, 5, 5, 0.5, 0, 0}, {1.2, 5.6, 5, 5, -0.5, 0, 0}}));
  const auto r = collide(sim, pair_touching);
  REQUIRE(r.contacts_seen == 1);
  const auto& g = sim.grains();
  const double m1 = 0.512, m2 = 1.728;
  CHECK(-(g.vx[0] - g.vx[1]) / 1.0 == Approx(c.grain_grain.restitution_normal).margin(1e-3));
  CHECK(r.touching_time == Approx(contact_duration(c.grain_grain, m1 * m2 / (m1 + m2))).margin(2 * c.dt));
  CHECK(m1 * g.vx[0] + m2 * g.vx[1] == Approx(m1 * 0.5 - m2 * 0.5).margin(1e-12));
}

TEST_CASE("head-on grain-wall collision restitutes e_n of the wall", "[collision]") {
  const Config c = test::free_space({"integration.dt=2e-5"});
  Simulation sim(c, test::grains_of({{1.0, 5, 5, 0.6, 0, 0, -1.0}}));
  const auto r = collide(sim, base_touching);
  REQUIRE(r.contacts_seen == 1);
  CHECK(sim.grains().vz[0] / 1.0 == Approx(c.grain_wall.restitution_normal).margin(1e-3));
  CHECK(r.touching_time == Approx(contact_duration(c.grain_wall, 1.0)).margin(2 * c.dt));
}

TEST_CASE("side walls restitute like the base", "[collision]") {
  const Config c = test::free_space({"integration.dt=2e-5"});
  Simulation sim(c, test::grains_of({{1.0, 5, 0.6, 5, 0, -1.0, 0}, {1.0, 5, 9.4, 5, 0, 1.0, 0}}));
  auto touching = [](const Simulation& s) { return s.walls().contact_count(s.grains()) > 0; };
  const auto r = collide(sim, touching);
  REQUIRE(r.contacts_seen == 1);
  CHECK(sim.grains().vy[0] == Approx(c.grain_wall.restitution_normal).margin(1e-3));
  CHECK(sim.grains().vy[1] == Approx(-c.grain_wall.restitution_normal).margin(1e-3));
}

TEST_CASE("oblique impact without sliding restitutes e_t at the contact point", "[collision]") {
  // A high friction keeps the contact on the spring: the tangential oscillator has the same
  // half period as the normal one, so the contact-point velocity comes back as -e_t of itself.
  const Config c = test::free_space({"integration.dt=2e-5", "contact.grain_wall.friction=100"});
  Simulation sim(c, test::grains_of({{1.0, 5, 5, 0.6, 0.1, 0, -1.0}}));
  const auto r = collide(sim, base_touching);
  REQUIRE(r.contacts_seen == 1);
  const auto& g = sim.grains();
  const double slip_after = g.vx[0] - 0.5 * g.wy[0];  // u_x = v_x + (ω × r n)_x with n = -z
  CHECK(slip_after / 0.1 == Approx(-c.grain_wall.restitution_tangential).margin(2e-3));
  // Angular momentum about the contact point is conserved: m v_x r + I ω_y stays m v_x0 r.
  CHECK(g.vx[0] * 0.5 + 0.1 * g.wy[0] == Approx(0.1 * 0.5).epsilon(1e-3));
}

TEST_CASE("oblique impact with sliding follows Coulomb's law", "[collision]") {
  const Config c = test::free_space({"integration.dt=2e-5", "contact.grain_wall.friction=0.1"});
  Simulation sim(c, test::grains_of({{1.0, 5, 5, 0.6, 2.0, 0, -1.0}}));
  double impulse_n = 0, impulse_t = 0;
  bool sliding_all_along = true;
  for (int s = 0; s < 100000; ++s) {
    sim.step();
    Vec3 f = Vec3::Zero();
    sim.walls().for_each_contact([&](const WallContact& contact) {
      if (contact.grain == 0 && contact.wall == base_wall) f = contact.force_on_wall;
    });
    if (f.squaredNorm() == 0) {
      if (impulse_n > 0) break;
      continue;
    }
    const double fn = std::abs(f.z()), ft = std::hypot(f.x(), f.y());
    sliding_all_along = sliding_all_along && ft == Approx(0.1 * fn).epsilon(1e-9);
    impulse_n += fn * c.dt;
    impulse_t += ft * c.dt;
  }
  CHECK(sliding_all_along);
  const auto& g = sim.grains();
  CHECK(2.0 - g.vx[0] == Approx(impulse_t).epsilon(1e-9));  // m = 1
  CHECK(impulse_t == Approx(0.1 * impulse_n).epsilon(1e-9));
  CHECK(g.wy[0] == Approx(impulse_t * 0.5 / 0.1).epsilon(1e-9));  // I = 0.1 for d = 1
}

TEST_CASE("the restitution error is first order in dt and about 2e-3 at the paper's dt", "[collision]") {
  // The dashpot force jumps at the start and the end of a contact, inside a step: an impulse error of
  // order γ v dt / m, which the time step alone controls (docs/model.md).
  auto wall_error = [](const char* dt) {
    const Config c = test::free_space({std::string("integration.dt=") + dt});
    Simulation sim(c, test::grains_of({{1.0, 5, 5, 0.6, 0, 0, -1.0}}));
    collide(sim, base_touching);
    return std::abs(sim.grains().vz[0] - c.grain_wall.restitution_normal);
  };
  const double coarse = wall_error("1e-4"), fine = wall_error("2.5e-5");
  INFO("|e_n - 0.8| at dt = 1e-4: " << coarse << ", at dt = 2.5e-5: " << fine);
  CHECK(coarse < 3e-3);
  CHECK(fine < coarse / 3);
}
