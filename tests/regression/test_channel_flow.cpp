// A short run of the paper's channel (small cross-section) at 21 degrees: the grains start flowing.
// Regenerate nothing: the assertions are physical (the flow accelerates down the slope), not stored numbers.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "app/run.hpp"
#include "unit/helpers.hpp"

using namespace flatchute;

TEST_CASE("the default channel at 21 degrees starts flowing down the slope", "[regression][channel]") {
  const Config c = test::config_with({"geometry.length=8", "geometry.width=10", "geometry.angle_deg=21",
                                      "run.duration=16", "output.snapshot_every=4", "output.checkpoint_every=16",
                                      "output.series_every=1"});
  const auto dir = test::scratch_dir("channel21");
  run_simulation(c, dir.string(), {.progress = false});
  std::ifstream in(dir / "series.csv");
  std::string line;
  std::vector<std::array<double, 5>> rows;  // time, KE, vx, distance, contacts
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 's') continue;
    std::stringstream ss(line);
    std::array<double, 7> v{};
    char comma;
    for (int k = 0; k < 7; ++k) ss >> v[k] >> comma;
    rows.push_back({v[1], v[2], v[3], v[4], v[5]});
  }
  REQUIRE(rows.size() == 17);
  // Released at rest-ish above the base, the grains land by t ≈ 6 and then flow down the slope.
  const auto& landed = rows[8];
  const auto& last = rows.back();
  INFO("t = " << last[0] << ", KE = " << last[1] << ", <vx> = " << last[2] << ", distance = " << last[3]);
  CHECK(rows[0][3] == 0.0);
  for (std::size_t k = 8; k < rows.size(); ++k) CHECK(rows[k][2] > 0.3);  // mean v_x (sqrt(gD))
  CHECK(last[3] - landed[3] > 4.0);   // travelled more than 4 D in the last 8 time units
  CHECK(last[4] > 150);               // a dense flow: many grain-grain contacts
  CHECK(last[1] > 0.05);              // and it has not stopped (mgD)
}
