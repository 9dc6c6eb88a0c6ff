// A single sphere on the inclined flat base: rolling without slip, or sliding.
#include <catch2/catch.hpp>

#include <cmath>

#include "helpers.hpp"
#include "integrate/simulation.hpp"

using namespace flatchute;

namespace {

//! Acceleration along the slope, measured between t = 1 and t = 3 after release at rest.
double acceleration(const Config& c, double* slip = nullptr) {
  const double theta = c.angle_deg * M_PI / 180;
  const double rest_overlap = std::cos(theta) / c.grain_wall.stiffness_normal;  // m g cos θ / k_n
  Simulation sim(c, test::grains_of({{1.0, 5, 5, 0.5 - rest_overlap, 0, 0, 0}}));
  const auto steps = static_cast<int>(std::round(1.0 / c.dt));
  for (int s = 0; s < steps; ++s) sim.step();
  const double v1 = sim.grains().vx[0];
  for (int s = 0; s < 2 * steps; ++s) sim.step();
  const double v3 = sim.grains().vx[0];
  if (slip) *slip = (sim.grains().vx[0] - 0.5 * sim.grains().wy[0]) / v3;
  return (v3 - v1) / 2.0;
}

}  // namespace

TEST_CASE("a sphere rolls without slip at 5/7 g sin(theta) when tan(theta) < 7 mu / 2", "[incline]") {
  const Config c = test::config_with({"geometry.angle_deg=21", "geometry.length=10", "geometry.width=10"});
  REQUIRE(std::tan(21 * M_PI / 180) < 3.5 * c.grain_wall.friction);
  double slip = 1;
  CHECK(acceleration(c, &slip) == Approx(5.0 / 7.0 * std::sin(21 * M_PI / 180)).epsilon(1e-3));
  CHECK(std::abs(slip) < 1e-3);
}

TEST_CASE("a sphere slides at g(sin(theta) - mu cos(theta)) when tan(theta) > 7 mu / 2", "[incline]") {
  const Config c = test::config_with(
      {"geometry.angle_deg=21", "geometry.length=10", "geometry.width=10", "contact.grain_wall.friction=0.05"});
  const double theta = 21 * M_PI / 180;
  REQUIRE(std::tan(theta) > 3.5 * 0.05);
  double slip = 0;
  CHECK(acceleration(c, &slip) == Approx(std::sin(theta) - 0.05 * std::cos(theta)).epsilon(1e-3));
  CHECK(slip > 0.1);
}
