// The threads of a time step's parallel region: the barrier they wait at and the values they combine.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <vector>

#include <omp.h>

#include "schedule/team.hpp"

using namespace flatchute;

namespace {
//! Rounds of: every thread writes its slot, waits, reads every slot, waits. Returns the slots read
//! with a value of another round (none, if each wait holds every thread until all have arrived).
long stale_reads(int threads, int rounds) {
  SpinBarrier barrier;
  barrier.start(threads);
  std::vector<long> slots(static_cast<std::size_t>(threads), -1);
  long stale = 0;
#pragma omp parallel num_threads(threads) reduction(+ : stale)
  {
    const Team team{omp_get_thread_num(), omp_get_num_threads(), nullptr, &barrier};
    for (int r = 0; r < rounds; ++r) {
      slots[static_cast<std::size_t>(team.thread)] = static_cast<long>(r) * threads + team.thread;
      team.wait();
      for (int u = 0; u < team.size; ++u) stale += slots[static_cast<std::size_t>(u)] != static_cast<long>(r) * threads + u;
      team.wait();
    }
  }
  return stale;
}
}  // namespace

TEST_CASE("the spin barrier holds every thread until all have arrived", "[team]") {
  omp_set_dynamic(0);
  CHECK(stale_reads(2, 20000) == 0);
  // More threads than the machine's 2 cores: a waiting thread must yield for the others to arrive.
  CHECK(stale_reads(5, 2000) == 0);
}

TEST_CASE("team values combine the same way at every step of one region", "[team]") {
  omp_set_dynamic(0);
  constexpr int threads = 3, steps = 5000;
  SpinBarrier barrier;
  barrier.start(threads);
  TeamValues<long> values;
  values.start(threads);
  long wrong = 0;
#pragma omp parallel num_threads(threads) reduction(+ : wrong)
  {
    const Team team{omp_get_thread_num(), omp_get_num_threads(), nullptr, &barrier};
    for (int s = 0; s < steps; ++s) {
      // One combine and one more wait a step, as in Simulation::advance.
      const long all = values.combine(team, 10L * s + team.thread, [](long a, long b) { return std::max(a, b); });
      wrong += all != 10L * s + threads - 1;
      team.wait();
    }
  }
  CHECK(wrong == 0);
}

TEST_CASE("the work shares move half-way to the threads' speeds once a window is full", "[team]") {
  WorkShares shares;
  shares.start(2);
  constexpr std::size_t slabs = 24;
  // Equal shares, 12 slabs each; thread 1 takes twice as long as thread 0 over its median step: a
  // tenth of its steps slower still (as if preempted) and a tenth as fast as thread 0's (which the
  // least busy step would have taken for its speed) do not count.
  for (int s = 0; s < WorkShares::window; ++s) {
    shares.worked(0, 1e-3);
    shares.worked(1, s % 10 == 3 ? 9e-3 : (s % 10 == 7 ? 1e-3 : 2e-3));
    if (s + 1 < WorkShares::window) {
      shares.end_step(slabs);
      CHECK(shares.shares()[0] == 0.5);  // nothing moves within a window
    }
  }
  shares.end_step(slabs);
  // Speeds 0.5 / 1 ms and 0.5 / 2 ms: thread 0 should take 2/3; half-way from 1/2 is 7/12.
  CHECK(shares.shares()[0] == Approx(7.0 / 12));
  CHECK(shares.shares()[1] == Approx(5.0 / 12));
  CHECK(shares.slabs(0, slabs).end == 14);
  CHECK(shares.slabs(1, slabs).begin == 14);
  // Every second of work counted, the slow step included (for --profile).
  CHECK(shares.busy()[0] == Approx(WorkShares::window * 1e-3));
  CHECK(shares.busy()[1] == Approx(WorkShares::window * (0.8 * 2e-3 + 0.1 * 9e-3 + 0.1 * 1e-3)));
}

TEST_CASE("a doorbell wakes its sleepers when rung, and a wait whose ring never comes still ends", "[team]") {
  omp_set_dynamic(0);
  SECTION("rung: every wait of many rounds ends, nearly all by the ring, none by a lost one") {
    // Two threads take turns: each waits, asleep at once (no spin), for the other's move.
    constexpr int rounds = 3000;
    Doorbell bell;
    std::atomic<int> turn{0};
#pragma omp parallel num_threads(2)
    {
      const int me = omp_get_thread_num();
      for (int r = me; r < 2 * rounds; r += 2) {
        bell.wait(0, [&] { return turn.load(std::memory_order_acquire) == r; });
        turn.store(r + 1, std::memory_order_release);
        bell.ring();
      }
    }
    CHECK(turn.load() == 2 * rounds);
    // A sleep ended by its slice with the turn come and no ring: the ringer lost its core between its
    // store and its ring (under the other tests' load), or the ring was lost.
    INFO("sleeps ended by their slice, unrung: " << bell.unrung_wakeups());
    CHECK(bell.unrung_wakeups() < rounds / 100);
  }
  SECTION("never rung: the sleeper finds the change at the end of a slice") {
    Doorbell bell;
    std::atomic<bool> changed{false};
    const double started = omp_get_wtime();
    double ended = 0;
#pragma omp parallel num_threads(2)
    {
      if (omp_get_thread_num() == 0) {
        bell.wait(0, [&] { return changed.load(std::memory_order_acquire); });
        ended = omp_get_wtime();
      } else {
        while (omp_get_wtime() < started + 0.05) {
        }
        changed.store(true, std::memory_order_release);  // and no ring: a lost wake-up
      }
    }
    CHECK(bell.unrung_wakeups() == 1);
    CHECK(ended - started < 0.05 + 10 * Doorbell::slice_ns * 1e-9);
  }
}
