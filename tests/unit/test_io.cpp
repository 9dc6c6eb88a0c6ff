// HDF5 snapshots, grain files and the XDMF sidecar.
#include <catch2/catch.hpp>

#include <fstream>
#include <regex>

#include "app/run.hpp"
#include "helpers.hpp"
#include "integrate/simulation.hpp"
#include "io/grain_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/initial_state.hpp"
#include "io/snapshot.hpp"
#include "walls/wall_force_profile.hpp"

using namespace flatchute;
using Catch::Matchers::Contains;

namespace {
Config small_channel(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"geometry.length=5", "geometry.width=6", "run.duration=0.2",
                                "output.snapshot_every=0.1", "output.checkpoint_every=0.2", "output.series_every=0.01"};
  o.insert(o.end(), extra.begin(), extra.end());
  return test::config_with(o);
}
}  // namespace

TEST_CASE("snapshot round trip, byte-identical rewrites", "[io]") {
  const auto dir = test::scratch_dir("snapshot_roundtrip");
  const Config c = small_channel({"geometry.base=bumpy", "initial.drop_height=0.7"});
  Simulation sim(c, initial_grains(c));
  WallForceProfile profile(c.width, c.wall_bin_width, c.wall_bin_height);
  sim.advance(8000, &profile);  // 0.8 time units: the grains have landed on the bumps
  const Snapshot a = make_snapshot(sim, profile);
  write_snapshot((dir / "a.h5").string(), a, c);
  write_snapshot((dir / "b.h5").string(), a, c);
  CHECK(test::file_bytes(dir / "a.h5") == test::file_bytes(dir / "b.h5"));
  CHECK(!std::filesystem::exists(dir / "a.h5.tmp"));
  const Snapshot b = read_snapshot((dir / "a.h5").string());
  CHECK(b.step == a.step);
  CHECK(b.time == a.time);
  CHECK(b.id == a.id);
  CHECK(b.diameter == a.diameter);
  CHECK(b.position == a.position);
  CHECK(b.velocity == a.velocity);
  CHECK(b.angular_velocity == a.angular_velocity);
  CHECK(b.base_grain_position == a.base_grain_position);
  CHECK(!b.base_grain_diameter.empty());
  CHECK(b.config_toml == to_toml(c));
  CHECK(b.wall_steps == 8000);
  for (int w = 0; w < wall_count; ++w) {
    CHECK(b.wall_normal[w] == a.wall_normal[w]);
    CHECK(b.wall_tangential[w] == a.wall_tangential[w]);
  }
  // The base carries the grains' weight: mean normal force on it pushes down (-z).
  double base_fz = 0;
  for (std::size_t k = 0; k < b.wall_normal[base_wall].size() / 3; ++k) base_fz += b.wall_normal[base_wall][3 * k + 2];
  CHECK(base_fz < 0);
  // A grain file may be a snapshot.
  const Grains g = read_grain_file((dir / "a.h5").string(), c);
  CHECK(g.size() == a.grain_count());
  CHECK(g.x[3] == a.position[9]);
}

TEST_CASE("truncated or foreign files give clear errors", "[io]") {
  const auto dir = test::scratch_dir("snapshot_errors");
  const Config c = small_channel();
  Simulation sim(c, initial_grains(c));
  write_snapshot((dir / "a.h5").string(), make_snapshot(sim, WallForceProfile(c.width, 0.25, 10)), c);
  const std::string bytes = test::file_bytes(dir / "a.h5");
  std::ofstream(dir / "cut.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  CHECK_THROWS_WITH(read_snapshot((dir / "cut.h5").string()), Contains("cut.h5"));
  CHECK_THROWS_WITH(read_snapshot((dir / "missing.h5").string()), Contains("does not exist"));
  {
    auto f = h5::File::create((dir / "other.h5").string());
    f.attribute("/", "format", std::string("something-else"));
    f.commit();
  }
  CHECK_THROWS_WITH(read_snapshot((dir / "other.h5").string()), Contains("not a flatchute snapshot"));
}

TEST_CASE("CSV grain files: read, validated, bad lines named", "[io]") {
  const auto dir = test::scratch_dir("grain_csv");
  const Config c = small_channel();
  auto file = [&](const char* name, const char* text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const Grains g = read_grain_file(file("ok.csv", "# two grains\nx,y,z,diameter,vx\n1,2,3,1.0,0.5\n6.5,3,1.2,0.9,0\n"), c);
  REQUIRE(g.size() == 2);
  CHECK(g.vx[0] == 0.5);
  CHECK(g.x[1] == Approx(1.5));  // wrapped into the period L = 5
  CHECK(grain_mass(g.diameter[1]) == Approx(0.729));
  CHECK_THROWS_WITH(read_grain_file(file("bad.csv", "x,y,z,diameter\n1,2,3,1.0\n1,2,abc,1.0\n"), c), Contains("bad.csv:3"));
  CHECK_THROWS_WITH(read_grain_file(file("wall.csv", "x,y,z,diameter\n1,7,3,1.0\n"), c), Contains("outside the walls"));
  CHECK_THROWS_WITH(read_grain_file(file("cols.csv", "x,y,z,size\n1,2,3,1.0\n"), c), Contains("unknown column 'size'"));
  CHECK_THROWS_WITH(read_grain_file(file("twice.csv", "x,y,z,diameter,x\n1,2,3,1.0,4\n"), c),
                    Contains("twice.csv:1: the column 'x' is named twice"));
  CHECK_THROWS_WITH(read_grain_file(file("short.csv", "x,y,z,diameter\n1,2,3\n"), c),
                    Contains("short.csv:2: 3 values, the header has 4"));
  CHECK_THROWS_WITH(read_grain_file(file("nan.csv", "x,y,z,diameter\n1,2,nan,1\n"), c),
                    Contains("nan.csv:2: column 'z' = 'nan' is not a finite number"));
}

TEST_CASE("the XDMF sidecar references datasets that exist", "[io]") {
  const auto dir = test::scratch_dir("xdmf");
  run_simulation(small_channel(), dir.string(), {.progress = false});
  std::ifstream in(dir / "snapshots.xdmf");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::regex ref(R"(>([^<>:]+\.h5):(/[^<]+)<)");
  int checked = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), ref); it != std::sregex_iterator(); ++it) {
    const std::string file = (*it)[1], dataset = (*it)[2];
    INFO(file << ":" << dataset);
    auto f = h5::File::open((dir / file).string());
    CHECK(f.exists(dataset));
    ++checked;
  }
  // Snapshots at t = 0, 0.1, 0.2: the vertex list, position, id, diameter, velocity, angular velocity.
  CHECK(checked == 3 * 6);
  CHECK_THAT(xml, Contains("<Time Value=\"0.2\"/>"));
}
