#pragma once
#include <algorithm>
#include <vector>

namespace flatchute {

//! A stretch of time a spinning thread did not run (seconds since a common start).
struct ClockGap {
  double begin, end;
};

//! Seconds covered by the union of several threads' gaps, clipped to [0, seconds]: the time during
//! which at least one of them was not running.
inline double seconds_in_any_gap(std::vector<ClockGap> gaps, double seconds) {
  std::sort(gaps.begin(), gaps.end(), [](const ClockGap& a, const ClockGap& b) { return a.begin < b.begin; });
  double covered = 0, reach = 0;
  for (const ClockGap& g : gaps) {
    const double begin = std::max(g.begin, reach), end = std::min(g.end, seconds);
    if (end > begin) covered += end - begin;
    reach = std::max(reach, g.end);
  }
  return covered;
}

}  // namespace flatchute
