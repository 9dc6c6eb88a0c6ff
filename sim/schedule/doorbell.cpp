#include "schedule/doorbell.hpp"

#include <cerrno>
#include <climits>
#include <ctime>

#if defined(__linux__)
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#else
#include <chrono>
#include <thread>
#endif

namespace flatchute {

void Doorbell::ring() {
  // The ringer's store to what is waited for, then its read of the sleepers: the fence keeps the
  // read after the store (a plain release store may be passed by a later load), so that a sleeper it
  // does not see has counted itself after the store, and sees the change when it checks.
  std::atomic_thread_fence(std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_relaxed) == 0) return;
  rings_.fetch_add(1, std::memory_order_seq_cst);
#if defined(__linux__)
  syscall(SYS_futex, &rings_, FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
#endif
}

bool Doorbell::sleep(std::uint32_t rung) {
#if defined(__linux__)
  const timespec slice{0, slice_ns};
  // The kernel sleeps only if the word still holds `rung`: a ring after the read above is not lost.
  const long r = syscall(SYS_futex, &rings_, FUTEX_WAIT_PRIVATE, rung, &slice, nullptr, 0);
  return r == 0 || errno != ETIMEDOUT;
#else
  std::this_thread::sleep_for(std::chrono::nanoseconds(slice_ns / 20));  // polls: no futex here
  return rings_.load(std::memory_order_seq_cst) != rung;
#endif
}

}  // namespace flatchute
