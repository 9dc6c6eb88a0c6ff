#pragma once
#include <atomic>
#include <cstdint>
#include <thread>

namespace flatchute {

//! \brief Where the threads of a team sleep until another one has changed what they wait for.
//!
//! A waiting thread spins first (the waits inside a step are short), then sleeps on the bell. The
//! thread that changes what they wait for rings it after its store; the handshake (the sleeper counts
//! itself, then checks; the ringer stores, then checks the count, both with sequentially consistent
//! order) wakes every sleeper that could have missed the change. A sleep also ends after
//! `slice_ns` whatever happens, and the sleeper checks again: a lost wake-up, were there one anywhere
//! (std::atomic::wait's notifier has no such fence: docs/reliability.md), costs a slice, not the run.
//! The bell never changes which thread computes what: the results are the same bytes.
class Doorbell {
 public:
  static constexpr long slice_ns = 2'000'000;  //!< the longest sleep before a check (2 ms)
  static constexpr int yields = 4;  //!< yields of the core between the spin and the sleep

  //! Returns once `done()` holds (another thread's change, made with a release store or stronger and
  //! followed by ring()): it spins `spins` pauses, yields the core `yields` times, then sleeps on the bell.
  template <class Done>
  void wait(int spins, Done&& done) {
    for (int spin = 0; spin < spins; ++spin) {
      if (done()) return;
#if defined(__x86_64__)
      __builtin_ia32_pause();
#endif
    }
    // Then a few yields: on a crowded core the thread waited for may be the one that gets it, which
    // is sooner than a sleep and a wake (and what std::atomic::wait does before it sleeps).
    for (int yield = 0; yield < yields; ++yield) {
      if (done()) return;
      std::this_thread::yield();
    }
    while (!done()) sleep_unless(done);
  }
  //! After the store that may end a wait: wakes the sleepers, a system call only when there is one.
  void ring();
  //! Sleeps that ended by their slice with the wait over and no ring: wake-ups that did not come.
  std::uint64_t unrung_wakeups() const { return unrung_.load(std::memory_order_relaxed); }

 private:
  template <class Done>
  void sleep_unless(Done& done) {
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    std::atomic_thread_fence(std::memory_order_seq_cst);  // pairs with ring()'s: it sees us, or we see its change
    const std::uint32_t rung = rings_.load(std::memory_order_seq_cst);
    // Woken by the end of the slice, with the wait over and no ring since: a wake-up that did not come
    // (or one whose ringer lost its core between its store and its ring). A ring that came while this
    // thread waited for a core after its slice is not one.
    if (!done() && !sleep(rung) && rings_.load(std::memory_order_seq_cst) == rung && done())
      unrung_.fetch_add(1, std::memory_order_relaxed);
    sleepers_.fetch_sub(1, std::memory_order_release);
  }
  //! Sleeps until the bell rings after `rung` or the slice ends; false when the slice ended.
  bool sleep(std::uint32_t rung);

  alignas(64) std::atomic<std::uint32_t> rings_{0};  //!< the futex word: rings so far
  std::atomic<std::uint32_t> sleepers_{0};
  std::atomic<std::uint64_t> unrung_{0};
};

}  // namespace flatchute
