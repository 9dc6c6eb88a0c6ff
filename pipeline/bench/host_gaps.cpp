// flatchute-host-gaps: how much of their time the machine's cores lose to the host (docs/performance.md,
// "The host's gaps"). One thread spins on each CPU the process may use, reading the clock; a step of
// the clock longer than a threshold is time the thread did not run (the virtual CPU was descheduled, or
// the guest kernel ran something else). A run whose threads meet at barriers loses the union of the
// cores' gaps (a gap on one core stops the other at its next barrier), two separate runs only each their
// own: the union against one core's share tells what the host leaves of a 2-thread speed-up. Between two
// reads of the clock each thread does a fixed piece of arithmetic: the pieces done a second of running
// time tell a core that runs slower without stopping (a busy neighbour on the host). Usage:
//   flatchute-host-gaps [SECONDS] [--threshold MICROSECONDS]
// Defaults: 2 s, 5 µs. Prints one line of JSON.
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "clock_gaps.hpp"

using flatchute::ClockGap;

namespace {

using Clock = std::chrono::steady_clock;

//! What one spinning thread saw.
struct Spun {
  std::vector<ClockGap> gaps;  //!< the steps of the clock longer than the threshold
  double pieces = 0;           //!< pieces of arithmetic done
};

//! Spins for `seconds` on the calling thread.
Spun spin(Clock::time_point start, double seconds, double threshold) {
  Spun spun;
  double last = std::chrono::duration<double>(Clock::now() - start).count(), x = 1.0 + 1e-9 * last;
  for (;;) {
    for (int k = 0; k < 64; ++k) x = x * 0.999999 + 1e-7;  // dependent: a fixed number of cycles
    spun.pieces += 1;
    const double now = std::chrono::duration<double>(Clock::now() - start).count();
    if (now - last > threshold) spun.gaps.push_back({last, now});
    last = now;
    if (now > seconds) break;
  }
  [[maybe_unused]] static volatile double kept;
  kept = x;  // the arithmetic is not optimised away
  return spun;
}

[[noreturn]] void usage(int code) {
  std::fputs("usage: flatchute-host-gaps [SECONDS] [--threshold MICROSECONDS]\n"
            "Spins one thread on each allowed CPU for SECONDS (default 2) and reports, as one line of JSON, the\n"
            "share of the time each lost in clock steps longer than the threshold (default 5 us), how many a\n"
            "second, and the share lost on either core (their union: what threads that meet at barriers lose); and\n"
            "how many fixed pieces of arithmetic each did a second while it ran (a core that runs slower).\n",
             code == 0 ? stdout : stderr);
  std::exit(code);
}

double positive_number(const char* text, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v > 0)) {
    std::fprintf(stderr, "error: %s must be a positive number, got '%s'\n", what, text);
    usage(2);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 2, threshold = 5e-6;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--help") == 0 || std::strcmp(argv[a], "-h") == 0) usage(0);
    if (std::strcmp(argv[a], "--threshold") == 0 && a + 1 < argc) {
      threshold = 1e-6 * positive_number(argv[++a], "--threshold (microseconds)");
    } else {
      seconds = positive_number(argv[a], "SECONDS");
    }
  }
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) {
    std::perror("error: sched_getaffinity");
    return 1;
  }
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &allowed)) cpus.push_back(c);
  std::vector<Spun> spun(cpus.size());
  std::vector<std::thread> threads;
  std::atomic<int> unbound{-1};  // a CPU a thread could not be bound to: its figures would be another's
  const Clock::time_point start = Clock::now();
  for (std::size_t t = 0; t < cpus.size(); ++t) {
    threads.emplace_back([&, t] {
      cpu_set_t one;
      CPU_ZERO(&one);
      CPU_SET(cpus[t], &one);
      if (pthread_setaffinity_np(pthread_self(), sizeof one, &one) != 0) unbound = cpus[t];
      spun[t] = spin(start, seconds, threshold);
    });
  }
  for (auto& t : threads) t.join();
  if (unbound >= 0) {
    std::fprintf(stderr, "error: could not bind a thread to CPU %d\n", unbound.load());
    return 1;
  }
  std::vector<ClockGap> all;
  std::printf("{\"seconds\": %g, \"threshold_us\": %g, \"cpus\": [", seconds, threshold * 1e6);
  for (std::size_t t = 0; t < cpus.size(); ++t) {
    const std::vector<ClockGap>& gaps = spun[t].gaps;
    double lost = 0;
    for (const ClockGap& g : gaps) lost += g.end - g.begin;
    all.insert(all.end(), gaps.begin(), gaps.end());
    std::printf("%s{\"cpu\": %d, \"lost_fraction\": %.4f, \"gaps_per_second\": %.0f, "
                "\"pieces_per_running_second\": %.4g}",
                t ? ", " : "", cpus[t], lost / seconds, static_cast<double>(gaps.size()) / seconds,
                spun[t].pieces / (seconds - lost));
  }
  std::printf("], \"lost_fraction_either\": %.4f}\n", flatchute::seconds_in_any_gap(all, seconds) / seconds);
  return 0;
}
