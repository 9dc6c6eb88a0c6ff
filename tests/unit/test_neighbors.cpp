// The cell-list Verlet build against an O(N^2) search, and the carrying-over of contact history.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "helpers.hpp"
#include "neighbor/spatial_sort.hpp"
#include "neighbor/verlet_list.hpp"

using namespace flatchute;

namespace {

std::vector<std::pair<std::uint32_t, std::uint32_t>> listed_pairs(const VerletList& list) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i)
    for (auto k = list.row_start[i]; k < list.row_start[i + 1]; ++k) out.emplace_back(i, list.partner[k]);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("Verlet list equals brute force on random configurations", "[neighbor]") {
  for (bool periodic_y : {false, true})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const Channel box{7.5, 9.0, periodic_y};
      Grains g = test::random_grains(600, box, 6.0, seed);
      VerletList list;
      list.build(g, box, 0.3);
      INFO("periodic_y " << periodic_y << " seed " << seed);
      const auto expected = brute_force_pairs(g, box, 0.3);
      CHECK(expected.size() > 1000);
      CHECK(listed_pairs(list) == expected);
      // In the simulation's spatial order, where the build skips the cells of lower indices.
      Grains sorted = g;
      sorted.permute(spatial_order(g, box, 1.5));
      list.build(sorted, box, 0.3);
      CHECK(listed_pairs(list) == brute_force_pairs(sorted, box, 0.3));
    }
}

TEST_CASE("grains far above the flow keep the search exact and the grid small", "[neighbor]") {
  const Channel box{6.0, 6.0, false};
  Grains g = test::random_grains(200, box, 4.0, 7);
  g.add(1000, 1.0, 3.0, 3.0, 5000.0);  // a ballistic grain, far above
  g.add(1001, 1.0, 3.3, 3.2, 5000.5);  // and its close neighbour up there
  g.add(1002, 1.0, 1.0, 1.0, 250.0);
  g.mobile_count = g.size();
  VerletList list;
  list.build(g, box, 0.3);
  CHECK(listed_pairs(list) == brute_force_pairs(g, box, 0.3));
  CHECK(list.find(200, 201) >= 0);
}

TEST_CASE("contact history survives a rebuild, and pairs of fixed grains are never listed", "[neighbor]") {
  const Channel box{6.0, 6.0, true};
  Grains g = test::random_grains(150, box, 3.0, 11);
  g.mobile_count = 100;  // the last 50 play the fixed grains of a bumpy base
  VerletList list;
  list.build(g, box, 0.3);
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i)
    for (auto k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      CHECK((i < 100 || list.partner[k] < 100));
      list.history[k].spring.x() = i + 0.001 * list.partner[k];
      list.touching[k] = static_cast<std::uint8_t>(k % 2);
    }
  g.x[0] += 0.01;  // a small move: the same pairs
  list.build(g, box, 0.3);
  bool all_kept = true;
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i)
    for (auto k = list.row_start[i]; k < list.row_start[i + 1]; ++k)
      all_kept = all_kept && list.history[k].spring.x() == i + 0.001 * list.partner[k] && list.touching[k] == k % 2;
  CHECK(all_kept);
  CHECK(!list.needs_rebuild(g, box));
  g.y[5] += 0.16;  // more than skin/2 across the flow
  CHECK(list.needs_rebuild(g, box));
}

TEST_CASE("contact history follows the grains through a reordering, on any number of threads", "[neighbor]") {
  const Channel box{6.0, 6.0, true};
  const Grains g = test::random_grains(300, box, 3.0, 12);
  VerletList before;
  before.build(g, box, 0.3);
  // A history on every pair but some (those have none to carry), touching or not.
  for (std::uint32_t i = 0; i + 1 < before.row_start.size(); ++i)
    for (auto k = before.row_start[i]; k < before.row_start[i + 1]; ++k) {
      if (k % 5 == 0) continue;
      before.history[k].spring = Vec3(i + 0.001 * before.partner[k], -1.0 - i, 0.5 * k);
      before.touching[k] = static_cast<std::uint8_t>(k % 2);
    }
  // New index i holds old grain order[i]; 7919 is prime to 300, so this is a permutation.
  std::vector<std::uint32_t> order(g.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = (i * 7919u) % 300u;
  Grains reordered = g;
  reordered.permute(order);
  for (int threads : {1, 3}) {
    VerletList after = before;
    test::rebuild_on_threads(after, reordered, box, &order, threads);
    INFO(threads << " threads");
    REQUIRE(after.pair_count() == before.pair_count());
    std::size_t carried = 0, mismatched = 0;
    for (std::uint32_t i = 0; i + 1 < after.row_start.size(); ++i)
      for (auto k = after.row_start[i]; k < after.row_start[i + 1]; ++k) {
        std::uint32_t a = order[i], b = order[after.partner[k]];
        const bool flipped = a > b;  // the spring is the first grain's motion relative to the second's
        if (flipped) std::swap(a, b);
        const std::int64_t old = before.find(a, b);
        REQUIRE(old >= 0);
        const Vec3 expected = flipped ? Vec3(-before.history[old].spring) : before.history[old].spring;
        mismatched += static_cast<std::size_t>(after.history[k].spring != expected || after.touching[k] != before.touching[old]);
        carried += static_cast<std::size_t>(expected != Vec3::Zero());
      }
    CHECK(mismatched == 0);
    CHECK(carried > 1000);
  }
}

TEST_CASE("the rebuild test follows displacements relative to the flow, and no touching pair is ever missed",
          "[neighbor]") {
  const Channel box{7.5, 9.0, false};
  Grains g = test::random_grains(600, box, 6.0, 5);
  VerletList list;
  list.build(g, box, 0.3);
  // A plug flow along x moves every grain by more than the skin: no pair comes closer.
  for (auto& x : g.x) x = std::fmod(x + 0.4, box.length);
  CHECK(!list.needs_rebuild(g, box));
  // A shear: displacements from 0 at the bottom to 0.28 at the top, half range 0.14 < skin/2.
  for (std::size_t i = 0; i < g.size(); ++i) g.x[i] = std::fmod(g.x[i] + 0.28 * g.z[i] / 6.0, box.length);
  CHECK(!list.needs_rebuild(g, box));
  // Every pair within contact reach + the skin left (0.3 − 2 · 0.14) is still listed.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> close = brute_force_pairs(g, box, 0.3 - 2 * 0.14);
  const auto listed = listed_pairs(list);
  bool all_listed = true;
  for (const auto& p : close) all_listed = all_listed && std::binary_search(listed.begin(), listed.end(), p);
  CHECK(close.size() > 500);
  CHECK(all_listed);
  // One grain moving across the flow by more than skin/2, or a stronger shear, calls for a rebuild.
  Grains across = g;
  across.y[7] += 0.16;
  CHECK(list.needs_rebuild(across, box));
  for (std::size_t i = 0; i < g.size(); ++i) g.x[i] = std::fmod(g.x[i] + 0.05 * g.z[i] / 6.0, box.length);
  CHECK(list.needs_rebuild(g, box));
}
