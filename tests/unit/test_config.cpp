// Config: every bad input is rejected before anything is written, with the key and what is allowed.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <vector>

#include "app/run.hpp"
#include "core/initial.hpp"
#include "helpers.hpp"
#include "io/initial_state.hpp"
#include "neighbor/verlet_list.hpp"

using namespace flatchute;
using Catch::Matchers::Contains;

TEST_CASE("defaults are the paper's table", "[config]") {
  const Config c = test::config_with({});
  CHECK(c.grain_grain.stiffness_normal == 2e5);
  CHECK(c.grain_wall.stiffness_normal == 2e5);
  CHECK(c.grain_grain.restitution_normal == 0.972);
  CHECK(c.grain_grain.restitution_tangential == 0.25);
  CHECK(c.grain_wall.restitution_normal == 0.8);
  CHECK(c.grain_wall.restitution_tangential == 0.35);
  CHECK(c.grain_grain.friction == 0.33);
  CHECK(c.grain_wall.friction == 0.596);
  CHECK(c.dt == 1e-4);
  CHECK(c.length == 20);
  CHECK(c.width == 68);
  CHECK(c.mass_holdup == 4);
  CHECK(c.polydispersity == 0.1);
  // H̃ = 4 over 20 x 68 D² with 10 % polydispersity: about 10,300 grains (docs/model.md).
  const auto n = grain_count_for_holdup(c);
  CHECK(n > 10000);
  CHECK(n < 10500);
}

TEST_CASE("bad configurations are rejected with the key and the allowed values", "[config]") {
  using V = std::vector<std::string>;
  auto rejects = [](V overrides, const std::string& text) {
    INFO(overrides[0]);
    CHECK_THROWS_WITH(test::config_with(overrides), Contains(text));
  };
  rejects(V{"contact.grain_grain.stiffness_normal=-5"}, "contact.grain_grain.stiffness_normal");
  rejects(V{"contact.grain_grain.stiffness_normal=-5"}, "(0, inf)");
  rejects(V{"contact.grain_wall.restitution_normal=1.2"}, "(0, 1]");
  rejects(V{"contact.grain_wall.restitution_tangential=0"}, "(0, 1]");
  rejects(V{"contact.grain_grain.friction=-0.1"}, "[0, inf)");
  rejects(V{"geometry.angle_deg=\"steep\""}, "a number is required");
  rejects(V{"geometry.side_walls=3"}, "true or false");
  rejects(V{"geometry.base=\"rough\""}, "\"flat\" or \"bumpy\"");
  rejects(V{"integration.dt=1e-3"}, "must be at most t_c/20");
  rejects(V{"integration.dt=1e-3"}, "integration.dt");
  rejects(V{"output.checkpoint_every=15"}, "multiple of output.snapshot_every");
  rejects(V{"output.series_every=0.00015"}, "whole number");
  rejects(V{"geometry.length=2"}, "geometry.length");
  rejects(V{"initial.kind=\"file\""}, "initial.file");
  CHECK_THROWS_WITH(test::config_with({"geometry.tilt=3"}), Contains("unknown config key 'geometry.tilt'"));
  CHECK_THROWS_WITH(parse_config("[geometry]\nangel_deg = 3\n", {}), Contains("unknown config key 'geometry.angel_deg'"));
  CHECK_THROWS_WITH(parse_config("[geometry\n", {}), Contains("not valid TOML"));
  CHECK_THROWS_WITH(test::config_with({"noequals"}), Contains("key=value"));
}

TEST_CASE("the resolved config round-trips through TOML", "[config]") {
  const Config c = test::config_with({"geometry.angle_deg=17.5", "geometry.base=bumpy", "run.seed=42",
                                      "geometry.side_walls=false", "initial.file=\"a b.csv\""});
  const std::string text = to_toml(c);
  CHECK(to_toml(parse_config(text, {})) == text);
  CHECK(parse_config(text, {}).angle_deg == 17.5);
  CHECK(parse_config(text, {}).base == BaseKind::bumpy);
  CHECK(parse_config(text, {}).initial_file == "a b.csv");
}

TEST_CASE("a rejected run writes nothing, and an existing run is not overwritten", "[config]") {
  const auto dir = test::scratch_dir("config_reject");
  Config c = test::config_with({"geometry.length=5", "geometry.width=5", "run.duration=0.01",
                                "output.snapshot_every=0.01", "output.checkpoint_every=0.01",
                                "initial.kind=\"file\"", "initial.file=\"/nonexistent/grains.csv\""});
  CHECK_THROWS_WITH(run_simulation(c, (dir / "run").string(), {.progress = false}), Contains("/nonexistent/grains.csv"));
  CHECK(!std::filesystem::exists(dir / "run"));  // nothing at all was written
  c = test::config_with({"geometry.length=5", "geometry.width=5", "run.duration=0.01", "output.snapshot_every=0.01",
                         "output.checkpoint_every=0.01"});
  run_simulation(c, (dir / "run").string(), {.progress = false});
  const auto before = test::tree_bytes(dir / "run");
  CHECK_THROWS_WITH(run_simulation(c, (dir / "run").string(), {.progress = false}), Contains("already holds a run"));
  CHECK(test::tree_bytes(dir / "run") == before);
}

TEST_CASE("docs/config.md documents every key with its default", "[config]") {
  std::ifstream in(std::string(FLATCHUTE_SOURCE_DIR) + "/docs/config.md");
  REQUIRE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& k : config_key_docs()) {
    INFO(k.key);
    CHECK_THAT(doc, Contains("`" + k.key + "`"));
    CHECK_THAT(doc, Contains("`" + k.default_value + "`"));
  }
}

TEST_CASE("the dropped assembly starts without overlaps, on flat and bumpy bases", "[config][initial]") {
  for (const char* base : {"geometry.base=flat", "geometry.base=bumpy", "geometry.base=bumpy_sparse", "geometry.base=bumpy_small"})
    // (bumpy_random's grains overlap one another slightly: its own test below)
    for (const char* walls : {"geometry.side_walls=true", "geometry.side_walls=false"}) {
      INFO(base << ", " << walls);
      const Config c = test::config_with({"geometry.length=8", "geometry.width=9", base, walls, "initial.drop_height=0.65",
                                          "grains.polydispersity=0.1"});
      const Grains g = initial_grains(c);
      CHECK(g.mobile_count == grain_count_for_holdup(c));
      CHECK(brute_force_pairs(g, Channel::from(c), 0.0).empty());  // no two bodies touch
      for (std::size_t i = 0; i < g.mobile_count; ++i) {
        CHECK(g.z[i] - 0.5 * g.diameter[i] > 0);
        if (c.side_walls) CHECK((g.y[i] - 0.5 * g.diameter[i] > 0 && g.y[i] + 0.5 * g.diameter[i] < c.width));
      }
      if (c.base == BaseKind::bumpy) CHECK(g.size() > g.mobile_count + 60);
    }
  CHECK_THROWS_WITH(test::config_with({"initial.drop_height=0.6"}), Contains("initial.drop_height"));
}

TEST_CASE("the random base: the bottom layer of a settled pack, fixed on the plane, the same for a seed", "[config][initial]") {
  const Config c = test::config_with({"geometry.length=6", "geometry.width=6", "geometry.base=bumpy_random",
                                      "grains.polydispersity=0.1", "initial.drop_height=0.65"});
  const Grains g = initial_grains(c);
  const std::size_t fixed = g.size() - g.mobile_count;
  CHECK(g.mobile_count == grain_count_for_holdup(c));
  CHECK(base_surface(c) == 0.55);
  double covered = 0;
  for (std::size_t i = g.mobile_count; i < g.size(); ++i) {
    CHECK(g.z[i] == 0.0);
    CHECK((g.diameter[i] >= 0.9 && g.diameter[i] <= 1.1));
    CHECK((g.y[i] >= 0.5 * g.diameter[i] - 1e-3 && g.y[i] <= c.width - 0.5 * g.diameter[i] + 1e-3));
    covered += std::numbers::pi / 4 * g.diameter[i] * g.diameter[i];
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      // Touching in the pack, centres at heights r_i and r_j: on the plane they overlap by at most
      // r_i + r_j − sqrt(d² − (r_i − r_j)²) < 0.006 D (fixed grains exert nothing on one another).
      const double dx = std::remainder(g.x[i] - g.x[j], c.length), dy = g.y[i] - g.y[j];
      CHECK(std::hypot(dx, dy) > 0.5 * (g.diameter[i] + g.diameter[j]) - 0.006);
    }
  }
  // A random monolayer on a plane: between random sequential adsorption's 0.55 and a dense 0.8.
  const double coverage = covered / (c.length * c.width);
  INFO("coverage " << coverage << ", " << fixed << " base grains");
  CHECK((coverage > 0.45 && coverage < 0.85));
  for (std::size_t i = 0; i < g.mobile_count; ++i) CHECK(g.z[i] - 0.5 * g.diameter[i] > base_surface(c));
  // The pack is drawn with its own seed: the same base for the same seed, another for another.
  const Grains again = initial_grains(c);
  CHECK(again.x == g.x);
  const Grains other = initial_grains(test::config_with({"geometry.length=6", "geometry.width=6", "geometry.base=bumpy_random",
                                                         "grains.polydispersity=0.1", "initial.drop_height=0.65", "run.seed=2"}));
  CHECK(std::vector<double>(other.x.begin() + other.mobile_count, other.x.end()) !=
        std::vector<double>(g.x.begin() + g.mobile_count, g.x.end()));
}

TEST_CASE("the bumpy bases: their lattices' grains, spacing and tops, the drop above them", "[config][initial]") {
  // L = 6, W = 10 between walls: rows every sqrt(3)/2 a from y = r to W − r, L/a grains a row.
  struct Expected {
    const char* base;
    double diameter, spacing;
    std::size_t fixed;
  };
  for (const Expected e : {Expected{"geometry.base=bumpy", 1.0, 1.0, 6 * 11}, Expected{"geometry.base=bumpy_sparse", 1.0, 1.5, 4 * 7},
                           Expected{"geometry.base=bumpy_small", 0.5, 0.5, 12 * 22}}) {
    INFO(e.base);
    const Config c = test::config_with({"geometry.length=6", "geometry.width=10", e.base, "initial.drop_height=0.65"});
    const Grains g = initial_grains(c);
    CHECK(g.size() - g.mobile_count == e.fixed);
    CHECK(base_surface(c) == 0.5 * e.diameter);
    double nearest = 1e9;
    for (std::size_t i = g.mobile_count; i < g.size(); ++i) {
      CHECK(g.diameter[i] == e.diameter);
      CHECK(g.z[i] == 0.0);
      CHECK((g.y[i] >= 0.5 * e.diameter && g.y[i] <= c.width - 0.5 * e.diameter));
      for (std::size_t j = i + 1; j < g.size(); ++j) {
        const double dx = std::remainder(g.x[i] - g.x[j], c.length), dy = g.y[i] - g.y[j];
        nearest = std::min(nearest, std::hypot(dx, dy));
      }
    }
    CHECK(nearest > 0.85 * e.spacing);  // the lattice's spacing, less twice the 5 % jitter
    CHECK(nearest < e.spacing);
    for (std::size_t i = 0; i < g.mobile_count; ++i) CHECK(g.z[i] - 0.5 * g.diameter[i] > base_surface(c));
  }
}
