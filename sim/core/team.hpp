#pragma once
#include <cstddef>
#include <vector>

#include <omp.h>

#include "core/work_shares.hpp"

namespace flatchute {

//! \brief The threads of one OpenMP parallel region, seen from one of them.
//!
//! A time step runs in a single parallel region (a region costs about two barriers to open and
//! close, ≈ 3 µs with 2 threads on the project's machine): its stages are called by every thread of
//! the team and split their work by `block()` (grains, the same blocks in every loop of a step) and
//! `slab_block()` (the slabs of one colour), by the team's WorkShares.
//! Called outside any region, the team is the calling thread alone, with everything.
struct Team {
  int thread = omp_get_thread_num();
  int size = omp_get_num_threads();
  WorkShares* shares = nullptr;  //!< equal shares when none

  using Block = WorkShares::Range;
  //! This thread's part of [0, n) grains.
  Block block(std::size_t n) const { return shared() ? shares->grains(thread, n) : equal(n); }
  //! This thread's part of [0, n) slabs of one colour.
  Block slab_block(std::size_t n) const { return shared() ? shares->slabs(thread, n) : equal(n); }
  //! Counts seconds of this thread's work on its grains or its slabs, for the shares to follow.
  void worked_on_grains(double seconds) const {
    if (shared()) shares->worked_on_grains(thread, seconds);
  }
  void worked_on_slabs(double seconds) const {
    if (shared()) shares->worked_on_slabs(thread, seconds);
  }
  bool leader() const { return thread == 0; }

 private:
  // A region may get fewer threads than the shares were made for (a nested or dynamic one): the
  // parts must still cover every index, so it splits equally.
  bool shared() const { return shares && shares->threads() == size; }
  Block equal(std::size_t n) const {
    const std::size_t threads = static_cast<std::size_t>(size), t = static_cast<std::size_t>(thread);
    return {n * t / threads, n * (t + 1) / threads};
  }
};

//! \brief One value per thread, combined after a barrier into the same value on every thread: a
//! reduction whose result does not depend on which thread found what (the combination must be
//! exact in any order, like min and max).
template <class Value>
class TeamValues {
 public:
  //! Before a region of `threads` threads (outside it).
  void start(int threads) { slots_.resize(static_cast<std::size_t>(threads)); }
  //! Stores this thread's value, waits for the others, and folds them all, in thread order, with
  //! `fold`. Every thread of the team calls it, once a region: a second combine could overwrite a
  //! slot another thread is still reading (the end of the region keeps them apart).
  template <class Fold>
  Value combine(const Team& team, const Value& mine, Fold fold) {
    slots_[static_cast<std::size_t>(team.thread)].value = mine;
#pragma omp barrier
    Value all = slots_[0].value;
    for (int t = 1; t < team.size; ++t) all = fold(all, slots_[static_cast<std::size_t>(t)].value);
    return all;
  }

 private:
  // A cache line each: the threads write their slots at the same moment.
  struct alignas(64) Slot {
    Value value;
  };
  std::vector<Slot> slots_;
};

}  // namespace flatchute
