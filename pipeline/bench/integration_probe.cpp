// flatchute-integration-probe: the integration pass alone, and how its cost depends on the cache (docs/performance.md,
// "The integration pass alone"). Runs the simulator's own pass (VelocityVerlet::advance) over n synthetic grains, on
// one thread, many times, and reports nanoseconds per grain; optionally reads `touch` other bytes
// between two passes, as the other stages of a step do. Usage:
//   flatchute-integration-probe [grains ...] [--touch BYTES ...]
// Defaults: 4000 10279 16000 18000 30000 grains, then 10279 grains with 0–8 MB touched.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/channel.hpp"
#include "core/grains.hpp"
#include "core/random.hpp"
#include "integrate/velocity_verlet.hpp"

using namespace flatchute;

namespace {

//! Seconds per grain of the pass over `n` grains, best of three rounds of `passes` passes, with
//! `touch` bytes read between two passes.
double pass_seconds_per_grain(std::size_t n, std::size_t touch) {
  const Channel box{20.0, 68.0, false};
  Grains g;
  for (std::size_t i = 0; i < n; ++i) {
    double u[4];
    uniform4(1, RandomPurpose::position, i, 0, u);
    g.add(static_cast<std::int64_t>(i), 0.9 + 0.2 * u[3], u[0] * box.length, u[1] * box.width, 1 + 10 * u[2],
          u[0] - 0.5, u[1] - 0.5, u[2] - 0.5);
  }
  g.mobile_count = n;
  const VelocityVerlet pass{1e-4, Vec3(0.36, 0, -0.93)};
  PredictedVelocities predicted;
  predicted.resize(n);
  pass.start_first_evaluation(g, predicted);
  const std::vector<double> x0 = g.x, y0 = g.y, z0 = g.z;
  const ReferencePositions reference{x0.data(), y0.data(), z0.data()};
  std::vector<double> other(touch / sizeof(double) + 1, 1.0);
  const std::size_t passes = std::max<std::size_t>(20, 20'000'000 / n);
  double best = 1e300, sink = 0;
  for (int round = 0; round < 3; ++round) {
    double seconds = 0;
    for (std::size_t p = 0; p < passes; ++p) {
      // One read per cache line of the other data, outside the timed pass.
      for (std::size_t q = 0; q < other.size(); q += 8) sink += other[q];
      const auto start = std::chrono::steady_clock::now();
      const DisplacementRange moved = pass.advance(g, box, true, predicted, reference, GrainShare{{0, n}, {n, n}});
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      sink += moved.across2;
    }
    best = std::min(best, seconds / static_cast<double>(passes * n));
  }
  [[maybe_unused]] static volatile double kept;
  kept = sink;  // the reads of the other memory are not optimised away
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> grains, touches;
  bool touch_args = false;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--touch") == 0) {
      touch_args = true;
      continue;
    }
    if (std::strcmp(argv[a], "--help") == 0 || std::strcmp(argv[a], "-h") == 0) {
      std::puts("usage: flatchute-integration-probe [GRAINS ...] [--touch BYTES ...]\n"
                "Times the simulator's integration pass (one thread) over GRAINS synthetic grains, and over\n"
                "10279 grains with BYTES of other memory read between two passes; prints ns per grain.");
      return 0;
    }
    char* end = nullptr;
    const unsigned long long v = std::strtoull(argv[a], &end, 10);
    if (end == argv[a] || *end != '\0' || v == 0) {
      std::fprintf(stderr, "error: '%s' is not a positive whole number (grains, or bytes after --touch)\n", argv[a]);
      return 2;
    }
    (touch_args ? touches : grains).push_back(static_cast<std::size_t>(v));
  }
  if (grains.empty() && touches.empty()) {
    grains = {4000, 10279, 16000, 18000, 30000};
    touches = {1, 1'000'000, 2'000'000, 3'000'000, 4'000'000, 8'000'000};
  }
  for (const std::size_t n : grains)
    std::printf("%7zu grains (%5.1f MB streamed by the pass)          %6.2f ns per grain\n", n,
                static_cast<double>(n) * 25 * sizeof(double) / 1e6, 1e9 * pass_seconds_per_grain(n, 0));
  for (const std::size_t t : touches)
    std::printf("  10279 grains, %5.1f MB touched between passes %6.2f ns per grain\n", static_cast<double>(t) / 1e6,
                1e9 * pass_seconds_per_grain(10279, t));
}
