// flatchute's LAMMPS variant (every key of contact.model at LAMMPS's reading) against LAMMPS's own
// trajectories of a few grains: tests/data/lammps/NAME.dump, written by tests/lammps/make_reference.py
// with Debian's LAMMPS 20220106 (gran/hooke/history, wall/gran hooke/history).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "integrate/simulation.hpp"
#include "io/grain_file.hpp"

using namespace flatchute;

namespace {

const std::string data_dir = std::string(FLATCHUTE_SOURCE_DIR) + "/tests/data/lammps/";

//! One grain in a dump frame: position, velocity, angular velocity.
using State = std::array<double, 9>;
//! step → LAMMPS id (1-based, the CSV's row order) → state.
using Dump = std::map<std::int64_t, std::map<std::int64_t, State>>;

Dump read_dump(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  Dump dump;
  std::string line;
  while (std::getline(in, line)) {
    if (line != "ITEM: TIMESTEP") continue;
    std::int64_t step = 0, count = 0;
    in >> step >> std::ws;
    std::getline(in, line);  // ITEM: NUMBER OF ATOMS
    in >> count >> std::ws;
    for (int k = 0; k < 5; ++k) std::getline(in, line);  // the box bounds and the ATOMS header
    for (std::int64_t n = 0; n < count; ++n) {
      std::int64_t id = 0;
      State s{};
      in >> id;
      for (double& v : s) in >> v;
      dump[step][id] = s;
    }
  }
  return dump;
}

//! The largest difference between our trajectory and LAMMPS's over every frame, each quantity
//! relative to its scale in the scenario (the largest |value| of its kind: positions, velocities,
//! angular velocities), so that a component that stays near zero does not ask for more than round-off.
double largest_difference(const std::string& scenario, const std::vector<std::string>& overrides) {
  const Config c = load_config(data_dir + scenario + ".toml",
                               [&] {
                                 std::vector<std::string> o = {"initial.file=\"" + data_dir + scenario + ".csv\""};
                                 o.insert(o.end(), overrides.begin(), overrides.end());
                                 return o;
                               }());
  const Dump lammps = read_dump(data_dir + scenario + ".dump");
  std::array<double, 3> scale{1e-300, 1e-300, 1e-300};
  for (const auto& [step, grains] : lammps)
    for (const auto& [id, s] : grains)
      for (int k = 0; k < 9; ++k) scale[k / 3] = std::max(scale[k / 3], std::abs(s[k]));
  Simulation sim(c, read_grain_file(c.initial_file, c));
  double worst = 0;
  for (const auto& [step, grains] : lammps) {
    sim.advance(step - sim.step_index());
    const Grains& g = sim.grains();
    for (std::size_t i = 0; i < g.size(); ++i) {
      const State ours{g.x[i], g.y[i], g.z[i], g.vx[i], g.vy[i], g.vz[i], g.wx[i], g.wy[i], g.wz[i]};
      const State& theirs = grains.at(g.id[i] + 1);
      for (int k = 0; k < 9; ++k) worst = std::max(worst, std::abs(ours[k] - theirs[k]) / scale[k / 3]);
    }
  }
  return worst;
}

const std::vector<std::string> scenarios = {"normal", "oblique", "walls", "rolling", "perched"};

}  // namespace

TEST_CASE("the LAMMPS variant follows LAMMPS's trajectories to round-off", "[contact][lammps]") {
  for (const auto& scenario : scenarios) {
    const double worst = largest_difference(scenario, {});
    INFO(scenario << ": largest difference " << worst);
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("each reading of contact.model moves the trajectories off LAMMPS's", "[contact][lammps]") {
  // Any one key back at flatchute's reading must show in some scenario, far above round-off (the
  // spring's turn least: the two turns differ at second order in the normal's rotation over a step): the test
  // above would otherwise not know whether that key reaches the contact law.
  const std::vector<std::string> ours = {"contact.model.sliding_spring=\"whole_force\"",
                                         "contact.model.spring_turn=\"rotate\"",
                                         "contact.model.dashpot_velocity=\"predicted\"",
                                         "contact.model.damping=\"restitution\""};
  for (const auto& key : ours) {
    double worst = 0;
    for (const auto& scenario : scenarios) worst = std::max(worst, largest_difference(scenario, {key}));
    INFO(key << ": largest difference " << worst);
    CHECK(worst > 1e-9);
  }
}
