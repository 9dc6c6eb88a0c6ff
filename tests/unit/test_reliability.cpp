// Bad input and faults: each gives a clear error or warning, and nothing half-written (docs/reliability.md).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "app/analyze.hpp"
#include "app/run.hpp"
#include "fit/sweep.hpp"
#include "helpers.hpp"
#include "io/grain_file.hpp"
#include "io/hdf5_file.hpp"

using namespace flatchute;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

Config small(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"geometry.length=6", "geometry.width=8", "geometry.angle_deg=21", "run.duration=0.4",
                                "output.snapshot_every=0.1", "output.checkpoint_every=0.2", "output.series_every=0.01",
                                "initial.drop_height=0.8"};
  o.insert(o.end(), extra.begin(), extra.end());
  return test::config_with(o);
}

fs::path grain_file(const std::string& name, const std::string& rows) {
  const auto dir = test::scratch_dir("grain_files");
  const auto path = dir / (name + ".csv");
  std::ofstream(path) << "diameter,x,y,z\n" << rows;
  return path;
}

}  // namespace

TEST_CASE("a grain file whose grains overlap each other or a wall is refused, naming them", "[reliability]") {
  const Config c = small();
  CHECK_THROWS_WITH(read_grain_file(grain_file("same", "1,2,4,3\n1,2,4,3\n").string(), c),
                    Contains("grain 0 (id 0) and grain 1 (id 1) overlap by 1 D"));
  CHECK_THROWS_WITH(read_grain_file(grain_file("deep", "1,2,4,3\n1,2.7,4,3\n").string(), c), Contains("overlap by 0.3 D"));
  CHECK_THROWS_WITH(read_grain_file(grain_file("wall", "1,2,0.2,3\n").string(), c), Contains("overlaps the side wall"));
  CHECK_THROWS_WITH(read_grain_file(grain_file("base", "1,2,4,0.3\n").string(), c), Contains("overlaps the base"));
  // Across the periodic x boundary too; a pack at rest (overlaps ~1e-4 D) is accepted.
  CHECK_THROWS_WITH(read_grain_file(grain_file("period", "1,0.2,4,3\n1,5.6,4,3\n").string(), c), Contains("overlap by 0.4 D"));
  CHECK(read_grain_file(grain_file("resting", "1,2,4,0.5\n1,2.9999,4,0.5\n").string(), c).size() == 2);
}

TEST_CASE("a non-finite position, velocity or force is found and named", "[reliability]") {
  Grains g = test::grains_of({{1.0, 1, 2, 3, 0, 0, 0}, {1.0, 3, 2, 3, 0, 0, 0}});
  CHECK_FALSE(first_non_finite(g));
  g.fz[1] = std::nan("");
  const auto bad = first_non_finite(g);
  REQUIRE(bad);
  CHECK(bad->grain == 1);
  CHECK(std::string(bad->quantity) == "force");
}

TEST_CASE("a damaged checkpoint is refused on resume, with its name", "[reliability]") {
  const Config c = small();
  const auto dir = test::scratch_dir("damaged_checkpoint");
  run_simulation(c, dir.string(), {.progress = false, .stop_after_step = 3000});
  const auto checkpoint = dir / "checkpoint.h5", intact = dir / "intact.h5";
  fs::copy_file(checkpoint, intact);
  const auto size = fs::file_size(checkpoint);
  // Wherever the damage is (metadata, indexes or data): at each eighth of the file.
  for (int eighth = 1; eighth < 8; ++eighth) {
    fs::copy_file(intact, checkpoint, fs::copy_options::overwrite_existing);
    {
      std::fstream f(checkpoint, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(static_cast<std::streamoff>(size * eighth / 8));
      const std::string junk(64, '\x5a');
      f.write(junk.data(), 64);
    }
    INFO("64 bytes damaged at " << size * eighth / 8 << " of " << size);
    CHECK_THROWS_WITH(run_simulation(c, dir.string(), {.resume = true, .progress = false}), Contains("checkpoint.h5"));
  }
}

TEST_CASE("a config path that is a directory is refused", "[reliability]") {
  CHECK_THROWS_WITH(load_config(test::scratch_dir("a_directory").string(), {}), Contains("not a regular file"));
  CHECK_THROWS_WITH(load_config("/nonexistent/run.toml", {}), Contains("does not exist"));
}

TEST_CASE("a run directory in use by another run is refused, and left as it is", "[reliability]") {
  const Config c = small();
  const auto dir = test::scratch_dir("locked");
  run_simulation(c, dir.string(), {.progress = false, .stop_after_step = 3000});
  const auto before = test::tree_bytes(dir);
  const int fd = ::open((dir / ".lock").c_str(), O_RDWR);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);  // another flatchute-sim holds it
  CHECK_THROWS_WITH(run_simulation(c, dir.string(), {.resume = true, .progress = false}), Contains("in use"));
  ::close(fd);
  CHECK(test::tree_bytes(dir) == before);
  run_simulation(c, dir.string(), {.resume = true, .progress = false});  // free again
}

TEST_CASE("a resume under a changed key names the key", "[reliability]") {
  const Config c = small();
  const auto dir = test::scratch_dir("changed_key");
  run_simulation(c, dir.string(), {.progress = false, .stop_after_step = 3000});
  Config other = c;
  other.angle_deg = 22;
  CHECK_THROWS_WITH(run_simulation(other, dir.string(), {.resume = true, .progress = false}),
                    Contains("geometry.angle_deg = 22.0 (not 21.0)"));
}

TEST_CASE("the analysis warns of a clipped window and of missing snapshots", "[reliability]") {
  const auto dir = test::scratch_dir("analysis_window");
  run_simulation(small(), dir.string(), {.progress = false});
  analysis::AnalyzeOptions o;
  o.window = 100;
  o.profiles.height = 30;  // the drop's top layers start above 20 D
  const auto clipped = analysis::analyse_run(dir.string(), o).summary.get("warnings");
  CHECK(clipped.value == 1);
  CHECK_THAT(clipped.note, Contains("clipped to [0, 0.4]"));
  fs::remove(dir / "snapshots" / "snap_000002.h5");
  const auto missing = analysis::analyse_run(dir.string(), o).summary.get("warnings");
  CHECK(missing.value == 2);
  CHECK_THAT(missing.note, Contains("1 of the 4 snapshots"));
  o.from = 0.35;  // no snapshot's interval lies inside [0.35, 0.4]
  CHECK_THROWS_WITH(analysis::analyse_run(dir.string(), o), Contains("no snapshot"));
}

TEST_CASE("a fit refuses a run given twice, by path or as a copy, and runs of different geometry or contacts", "[reliability]") {
  const auto root = test::scratch_dir("fit_inputs");
  analysis::AnalyzeOptions o;
  o.window = 0.3;
  o.profiles.height = 30;  // the drop's top layers start above 20 D
  auto analysed = [&](const std::string& name, std::vector<std::string> extra) {
    run_simulation(small(extra), (root / name).string(), {.progress = false});
    analysis::write_run_analysis((root / (name + "-analysis")).string(), analysis::analyse_run((root / name).string(), o));
    return (root / (name + "-analysis")).string();
  };
  const auto a = analysed("a", {}), b = analysed("b", {"geometry.angle_deg=23"}),
             w = analysed("w", {"geometry.width=9"}), mu = analysed("mu", {"contact.grain_wall.friction=0.4"});
  CHECK_THROWS_WITH(analysis::fit_sweep({a, b, a}), Contains("given twice"));
  fs::copy(a, root / "a-copy", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  CHECK_THROWS_WITH(analysis::fit_sweep({a, b, (root / "a-copy").string()}), Contains("the same run given twice"));
  CHECK_THROWS_WITH(analysis::fit_sweep({a, w}), Contains("geometry.width"));
  CHECK_THROWS_WITH(analysis::fit_sweep({a, mu}), Contains("contact.grain_wall.friction"));
}

TEST_CASE("a grain file the step cannot follow, or that is not one, is refused before anything runs", "[reliability]") {
  const Config c = small();
  auto refused = [&](const std::string& name, const std::string& text, const std::string& why) {
    const auto path = test::scratch_dir("grain_files") / (name + ".csv");
    std::ofstream(path, std::ios::binary) << text;
    CHECK_THROWS_AS(read_grain_file(path.string(), c), ConfigError);
    CHECK_THROWS_WITH(read_grain_file(path.string(), c), Contains(why));
  };
  refused("fast", "diameter,x,y,z,vx\n1,2,4,3,1e300\n", "a grain moves at 1e+300 sqrt(gD)");
  refused("spin", "diameter,x,y,z,wy\n1,2,4,3,1e5\n", "at most 31.62 sqrt(gD) is allowed");
  // dt = 1e-4 resolves contacts of grains of 0.9 D, not of a 0.05 D grain (t_c/20 = 2.8e-6).
  refused("tiny", "diameter,x,y,z\n0.05,2,4,3\n1,4,4,3\n", "grains of diameter 0.05 D");
  refused("half_id", "id,diameter,x,y,z\n1.5,1,2,4,3\n", "an id is a whole number");
  refused("binary", std::string("diameter,x,y,z\n1,2,\0\0\0", 21), "a control character (byte 0x00)");
  refused("one_line", "diameter,x,y,z\n" + std::string(10000, '1'), "a line longer than 4096 characters");
  refused("infinite", "diameter,x,y,z\n1,2,4,inf\n", "not a finite number");
  const auto dir = test::scratch_dir("grain_files");
  CHECK_THROWS_WITH(read_grain_file(dir.string(), c), Contains("is not a file (a directory?)"));
  // An HDF5 grain file's values are checked too.
  const auto h5_path = (dir / "nan.h5").string();
  {
    auto f = h5::File::create(h5_path);
    f.create_group("/grains");
    f.write("/grains/id", "", std::vector<std::int64_t>{0});
    f.write("/grains/diameter", "D", std::vector<double>{1});
    f.write("/grains/position", "D", std::vector<double>{2, 4, 3}, 3);
    f.write("/grains/velocity", "sqrt(gD)", std::vector<double>{std::nan(""), 0, 0}, 3);
    f.write("/grains/angular_velocity", "sqrt(g/D)", std::vector<double>{0, 0, 0}, 3);
    f.commit();
  }
  CHECK_THROWS_WITH(read_grain_file(h5_path, c), Contains("a value is not finite"));
}

TEST_CASE("a holdup of no grain or of more than memory holds, and a step count past 2^53, are refused", "[reliability]") {
  CHECK_THROWS_WITH(run_simulation(small({"grains.mass_holdup=0.001"}), test::scratch_dir("empty").string(), {.progress = false}),
                    Contains("and a run needs at least one"));
  CHECK_THROWS_WITH(run_simulation(small({"grains.mass_holdup=1e9"}), test::scratch_dir("huge").string(), {.progress = false}),
                    Contains("this machine's memory holds at most"));
  CHECK_THROWS_WITH(test::config_with({"run.duration=1e15"}), Contains("a run counts at most 2^53"));
  CHECK_THROWS_WITH(small({"initial.stream_velocity=100"}), Contains("at most 33.33 sqrt(gD)"));
}

TEST_CASE("a string value with a newline or a quote is written to config.toml as TOML that reads back", "[reliability]") {
  Config c = small();
  c.initial_file = "a\nb\"c\\d\te";
  const Config back = parse_config(to_toml(c), {});
  CHECK(back.initial_file == c.initial_file);
}

TEST_CASE("a LAMMPS data file or dump is a start: ids less 1, its density, atoms and columns checked", "[reliability]") {
  const Config c = small();
  auto data = [&](const std::string& name, const std::string& atoms, const std::string& velocities) {
    const auto path = test::scratch_dir("lammps_data") / (name + ".data");
    std::ofstream(path) << "title\n\n2 atoms\n1 atom types\n\n0 6 xlo xhi\n0 8 ylo yhi\n0 20 zlo zhi\n\nAtoms # sphere\n\n"
                        << atoms << "\nVelocities\n\n" << velocities;
    return path.string();
  };
  const std::string rho = "1.909859317102744";
  const Grains g = read_grain_file(data("good", "1 1 1 " + rho + " 2 4 3\n2 1 0.9 " + rho + " 4 4 3\n",
                                        "1 0.5 0 0 0 1 0\n2 0 0 0 0 0 0\n"), c);
  REQUIRE(g.size() == 2);
  CHECK(g.id[0] == 0);
  CHECK(g.id[1] == 1);
  CHECK(g.vx[0] == 0.5);
  CHECK(g.wy[0] == 1);
  CHECK(g.diameter[1] == 0.9);
  CHECK_THROWS_WITH(read_grain_file(data("dense", "1 1 1 2.5 2 4 3\n", "1 0 0 0 0 0 0\n"), c), Contains("is not 6/π"));
  CHECK_THROWS_WITH(read_grain_file(data("type", "1 3 1 " + rho + " 2 4 3\n", "1 0 0 0 0 0 0\n"), c), Contains("atom type 3"));
  CHECK_THROWS_WITH(read_grain_file(data("still", "1 1 1 " + rho + " 2 4 3\n", ""), c), Contains("has no line in Velocities"));
  CHECK_THROWS_WITH(read_grain_file(data("base", "1 1 1 " + rho + " 2 4 3\n2 2 1 " + rho + " 2 4 0\n",
                                         "1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n"), c), Contains("geometry.base = flat"));
  // A dump's last frame, by its columns' names.
  auto dump = [&](const std::string& name, const std::string& text) {
    const auto path = test::scratch_dir("lammps_data") / (name + ".dump");
    std::ofstream(path) << text;
    return path.string();
  };
  const std::string frame = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff ff\n0 6\n0 8\n0 20\n";
  const Grains d = read_grain_file(dump("two_frames", frame + "ITEM: ATOMS id type x y z radius\n1 1 2 4 3 0.5\n" + frame +
                                                        "ITEM: ATOMS type id radius x y z vx\n1 3 0.45 2 4 2.5 0.25\n"), c);
  REQUIRE(d.size() == 1);
  CHECK(d.id[0] == 2);
  CHECK(d.diameter[0] == 0.9);
  CHECK(d.z[0] == 2.5);
  CHECK(d.vx[0] == 0.25);
  CHECK_THROWS_WITH(read_grain_file(dump("no_size", frame + "ITEM: ATOMS id type x y z\n1 1 2 4 3\n"), c),
                    Contains("neither a diameter nor a radius column"));
}
