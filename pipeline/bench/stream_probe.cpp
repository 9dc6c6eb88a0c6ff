// flatchute-stream-probe: the memory bandwidth one thread of this machine reaches, by working-set size
// (docs/performance.md, "How far from the memory's limit"). STREAM's kernels on three arrays of doubles
// whose sum is the working set: read (s += a[i]), copy (b[i] = a[i]), triad (a[i] = b[i] + q c[i]),
// each repeated until about 0.2 s have passed, best of five. Bytes are counted as STREAM counts them
// (8 per element read or written; a write's line fill is not counted). Usage:
//   flatchute-stream-probe [MEGABYTES ...]
// Defaults: 0.25 1 4 16 64 512 MB. Prints one line of JSON per size, in GB/s (10⁹ bytes a second).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

//! Best GB/s of `kernel` (one pass over n elements moving `bytes_per_element`), five rounds.
template <class Kernel>
double best_rate(std::size_t n, double bytes_per_element, Kernel&& kernel) {
  double best = 0;
  for (int round = 0; round < 5; ++round) {
    std::size_t passes = 0;
    const auto start = Clock::now();
    double seconds = 0;
    while (seconds < 0.2) {
      kernel();
      ++passes;
      seconds = std::chrono::duration<double>(Clock::now() - start).count();
    }
    best = std::max(best, static_cast<double>(passes) * static_cast<double>(n) * bytes_per_element / seconds / 1e9);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes_mb;
  for (int k = 1; k < argc; ++k) {
    char* end = nullptr;
    const double mb = std::strtod(argv[k], &end);
    if (end == argv[k] || *end || !(mb > 0) || mb > 65536) {
      std::fprintf(stderr, "flatchute-stream-probe: '%s' is not a size in MB in (0, 65536]\n", argv[k]);
      return 2;
    }
    sizes_mb.push_back(mb);
  }
  if (sizes_mb.empty()) sizes_mb = {0.25, 1, 4, 16, 64, 512};
  for (const double mb : sizes_mb) {
    const auto n = std::max<std::size_t>(64, static_cast<std::size_t>(mb * 1e6 / (3 * sizeof(double)))) / 8 * 8;
    std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.5);
    double* __restrict pa = a.data();
    double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
    volatile double sink = 0;
    const double read = best_rate(n, 8, [&] {
      // Eight independent sums (a vector of them): one chain of additions would time the adder's latency.
      double s[8] = {};
      for (std::size_t i = 0; i + 8 <= n; i += 8)
        for (int k = 0; k < 8; ++k) s[k] += pa[i + k];
      sink = sink + s[0] + s[7];
    });
    const double copy = best_rate(n, 16, [&] {
      for (std::size_t i = 0; i < n; ++i) pb[i] = pa[i];
      asm volatile("" ::: "memory");
    });
    const double triad = best_rate(n, 24, [&] {
      for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + 0.5 * pc[i];
      asm volatile("" ::: "memory");
    });
    std::printf("{\"working_set_mb\": %g, \"read_gb_s\": %.1f, \"copy_gb_s\": %.1f, \"triad_gb_s\": %.1f}\n", mb, read,
                copy, triad);
    std::fflush(stdout);
  }
  return 0;
}
