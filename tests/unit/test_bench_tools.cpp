#include <catch2/catch.hpp>

#include "clock_gaps.hpp"

using namespace flatchute;

TEST_CASE("the host's gaps on either core: overlaps counted once, the end of the window clips", "[bench]") {
  // Core 0 stopped over [1, 3) and [6, 7); core 1 over [2, 4) (overlapping the first) and [9, 12),
  // which runs past the 10 s window: either core was stopped over [1, 4), [6, 7) and [9, 10).
  const std::vector<ClockGap> gaps{{1, 3}, {6, 7}, {2, 4}, {9, 12}};
  CHECK(seconds_in_any_gap(gaps, 10) == Approx(5.0));
  // A gap inside another adds nothing; gaps that only touch add up.
  CHECK(seconds_in_any_gap({{0, 4}, {1, 2}}, 10) == Approx(4.0));
  CHECK(seconds_in_any_gap({{0, 1}, {1, 2}}, 10) == Approx(2.0));
  CHECK(seconds_in_any_gap({}, 10) == 0.0);
}
