#pragma once
#include <array>
#include <filesystem>
#include <map>
#include <fstream>
#include <iterator>
#include <string>

#include <omp.h>

#include "core/config.hpp"
#include "core/grains.hpp"
#include "core/random.hpp"
#include "neighbor/verlet_list.hpp"
#include "schedule/team.hpp"

namespace flatchute::test {

//! Defaults of the paper with `overrides` applied.
inline Config config_with(const std::vector<std::string>& overrides) { return parse_config("", overrides, "<test>"); }

//! A box for collision tests: no gravity, room enough that the walls stay far away.
inline Config free_space(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"geometry.gravity=0", "geometry.length=10", "geometry.width=10",
                                "run.duration=1", "output.snapshot_every=1", "output.checkpoint_every=1"};
  o.insert(o.end(), extra.begin(), extra.end());
  return config_with(o);
}

//! Grains dropped on a level base: they settle within a few time units, and with
//! run.stop_when_averaged the run ends as a stopped flow once at rest over the rest interval (steady_interval = 2).
inline std::vector<std::string> settling_pile(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {
      "geometry.length=6", "geometry.width=10", "grains.mass_holdup=2", "initial.drop_height=0.7",
      "geometry.angle_deg=0", "run.duration=40", "run.stop_when_averaged=true", "output.snapshot_every=1",
      "output.checkpoint_every=5", "output.series_every=0.05", "averaging.sample_every=0.1", "averaging.block=5",
      "averaging.window=25", "averaging.steady_interval=2"};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

inline Grains grains_of(std::initializer_list<std::array<double, 7>> rows) {  // d, x, y, z, vx, vy, vz
  Grains g;
  std::int64_t id = 0;
  for (const auto& r : rows) g.add(id++, r[0], r[1], r[2], r[3], r[4], r[5], r[6]);
  g.mobile_count = g.size();
  return g;
}

inline std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

//! A fresh, empty directory under the build tree.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::current_path() / "test-scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

//! Every regular file under `dir`, relative path → bytes.
inline std::map<std::string, std::string> tree_bytes(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[std::filesystem::relative(e.path(), dir).string()] = file_bytes(e.path());
  return out;
}

struct ThreadCount {  // sets the OpenMP thread count for one scope
  int saved;
  explicit ThreadCount(int n) : saved(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(saved); }
};

//! `n` grains of diameters 0.8–1.2 D at random in the box up to `height` (D), all mobile.
inline Grains random_grains(std::size_t n, const Channel& box, double height, std::uint64_t seed) {
  Grains g;
  for (std::size_t i = 0; i < n; ++i) {
    double u[4];
    uniform4(seed, RandomPurpose::position, i, 0, u);
    g.add(static_cast<std::int64_t>(i), 0.8 + 0.4 * u[3], u[0] * box.length, u[1] * box.width, u[2] * height);
  }
  g.mobile_count = n;
  return g;
}

//! The rebuild by every thread of a team of `threads`, as the time step runs it.
template <class History>
void rebuild_on_threads(ContactList<History>& list, const Grains& g, const Channel& box,
                        const std::vector<std::uint32_t>* previous_index, int threads) {
  ThreadCount count(threads);
  const std::size_t old_rows = list.row_count();
#pragma omp parallel
  {
    const Team team;
    const typename ContactList<History>::BuildShare share{team.thread, team.size, team.block(g.size()),
                                                          team.block(old_rows)};
    list.rebuild(g, box, share, previous_index, [&team] { team.wait(); }, [&team](auto&& work) { team.single(work); });
  }
}

}  // namespace flatchute::test
