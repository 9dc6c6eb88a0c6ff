#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <omp.h>

#include "core/grains.hpp"
#include "core/index_range.hpp"
#include "schedule/doorbell.hpp"
#include "schedule/work_shares.hpp"

namespace flatchute {

//! \brief A barrier for the threads of one parallel region that waits by spinning, then by yielding.
//!
//! libgomp's barrier (and std::barrier) make a system call (futex) at every barrier, whether or not a
//! thread sleeps; a step has several barriers, so that call would be a fixed cost of every step. A
//! waiting thread here spins for longer than the waits inside a step last (a thread that has begun to
//! sleep wakes late), then sleeps until the last one arrives (std::atomic::wait), so that with other
//! work on the cores the thread it waits for gets one. With more threads than cores it spins only
//! briefly, as libgomp throttles its own spinning: the thread it waits for needs the core.
class SpinBarrier {
 public:
  //! For `threads` threads (outside any region that uses it).
  void start(int threads) {
    threads_ = threads, arrived_.store(0), generation_.store(0);
    // More threads than cores: the thread waited for is likely waiting for a core, so sleep soon.
    spins_ = threads > omp_get_num_procs() ? spins_when_crowded : spins_before_sleeping;
  }
  int threads() const { return threads_; }
  std::uint64_t unrung_wakeups() const { return bell_.unrung_wakeups(); }
  //! How many pauses a waiting thread spins before it sleeps.
  int spins() const { return spins_; }
  //! Returns once all the threads have called it; what each wrote before is then visible to all.
  void wait() {
    wait([] {});
  }
  //! The same, and the last thread to arrive calls `last_arrived()` before any returns: it sees what
  //! every thread wrote before, and every thread sees what it writes.
  template <class Completion>
  void wait(Completion&& last_arrived) {
    const unsigned generation = generation_.load(std::memory_order_relaxed);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == threads_ - 1) {
      last_arrived();
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(generation + 1, std::memory_order_release);
      bell_.ring();  // a system call only when a thread sleeps
      return;
    }
    bell_.wait(spins_, [this, generation] { return generation_.load(std::memory_order_acquire) != generation; });
  }

 private:
  static constexpr int spins_before_sleeping = 1000;  //!< a pause is ≈ 20 ns here
  static constexpr int spins_when_crowded = 50;
  int threads_ = 1, spins_ = spins_before_sleeping;
  // Each on its own cache line: arriving threads write one, waiting ones read the other.
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
  Doorbell bell_;
};

//! \brief The threads of one OpenMP parallel region, seen from one of them: the schedule of a step.
//!
//! The time steps of a run share one parallel region (opening and closing one per step would cost
//! more than a barrier, Simulation::advance): the step (integrate/simulation.cpp) gives each stage
//! the part of the work this thread takes, `block()` (grains, the same blocks in every loop of a
//! step: `grains()`) and `slab_block()` (the slabs of one colour), by the team's WorkShares, and waits
//! for the other threads between the stages that need it (`wait()`, `single()`). The stages
//! themselves (sim/neighbor, contact, walls, integrate) see only their ranges and their slot.
//! Called outside any region, the team is the calling thread alone, with everything: the serial
//! schedule of the same step.
struct Team {
  int thread = omp_get_thread_num();
  int size = omp_get_num_threads();
  WorkShares* shares = nullptr;  //!< equal shares when none
  SpinBarrier* barrier = nullptr;  //!< OpenMP's barrier when none

  using Block = WorkShares::Range;
  //! This thread's part of [0, n) grains.
  Block block(std::size_t n) const { return shared() ? shares->grains(thread, n) : equal(n); }
  //! This thread's part of [0, n) slabs of one colour.
  Block slab_block(std::size_t n) const { return shared() ? shares->slabs(thread, n) : equal(n); }
  //! This thread's grains of `g`: its block of the mobile ones and of the fixed ones (a bumpy base's).
  GrainShare grains(const Grains& g) const {
    const Block fixed = block(g.size() - g.mobile_count);
    return {block(g.mobile_count), {g.mobile_count + fixed.begin, g.mobile_count + fixed.end}};
  }
  //! Counts seconds of this thread's work, for the shares to follow.
  void worked(double seconds) const {
    if (shared()) shares->worked(thread, seconds);
  }
  bool leader() const { return thread == 0; }
  //! Waits for the other threads of the team (a barrier of all of them).
  void wait() const {
    if (size == 1) return;
    if (barrier && barrier->threads() == size) {
      barrier->wait();
    } else {
#pragma omp barrier
    }
  }
  //! Waits until another thread of the team has stored `value` (or more) in `stamp` (with release order,
  //! then rung `bell`), spinning as the team's barrier does; what that thread wrote before is then
  //! visible to this one.
  void wait_until(const std::atomic<std::uint64_t>& stamp, std::uint64_t value, Doorbell& bell) const {
    bell.wait(barrier ? barrier->spins() : 0, [&stamp, value] { return stamp.load(std::memory_order_acquire) >= value; });
  }
  //! Has one thread of the team run `work()` while the others wait; returns on every thread once it is done.
  template <class Work>
  void single(Work&& work) const {
#pragma omp single
    work();
  }
  //! The same, with `last_arrived()` called by one thread while all of them are in the barrier.
  template <class Completion>
  void wait(Completion&& last_arrived) const {
    if (size == 1) {
      last_arrived();
    } else if (barrier && barrier->threads() == size) {
      barrier->wait(last_arrived);
    } else {
#pragma omp barrier
#pragma omp single
      last_arrived();  // the single's own barrier holds the others until it returns
    }
  }

 private:
  // A region may get fewer threads than the shares were made for (a nested or dynamic one): the
  // parts must still cover every index, so it splits equally.
  bool shared() const { return shares && shares->threads() == size; }
  Block equal(std::size_t n) const {
    const std::size_t threads = static_cast<std::size_t>(size), t = static_cast<std::size_t>(thread);
    return {n * t / threads, n * (t + 1) / threads};
  }
};

//! \brief The threads a run's steps are scheduled on, between two parallel regions: their barrier and
//! their work shares. Inside a region, `team()` is the calling thread's view of them.
class Threads {
 public:
  //! For a region of `threads` threads (outside it): the shares kept if they are for as many.
  void start(int threads) { shares_.start(threads), barrier_.start(threads); }
  Team team() { return Team{omp_get_thread_num(), omp_get_num_threads(), &shares_, &barrier_}; }
  WorkShares& shares() { return shares_; }
  const WorkShares& shares() const { return shares_; }
  const SpinBarrier& barrier() const { return barrier_; }

 private:
  WorkShares shares_;  //!< the threads' shares of the work, following their speeds (the bytes do not depend on them)
  SpinBarrier barrier_;
};

//! \brief This thread's work from construction to destruction, counted for the work shares to follow
//! (Team::worked); `pause()` before a wait for another thread and `resume()` after it leave the wait out.
class WorkTimer {
 public:
  explicit WorkTimer(const Team& team) : team_(team), started_(omp_get_wtime()) {}
  ~WorkTimer() { pause(); }
  WorkTimer(const WorkTimer&) = delete;
  WorkTimer& operator=(const WorkTimer&) = delete;
  void pause() {
    if (started_ >= 0) team_.worked(omp_get_wtime() - started_), started_ = -1;
  }
  void resume() { started_ = omp_get_wtime(); }

 private:
  const Team& team_;
  double started_;  //!< omp_get_wtime() when the work (re)started; −1 while paused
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
  //! `fold`. Every thread of the team calls it; a second combine must come after another wait of the
  //! team (Team::wait), or it could overwrite a slot another thread is still reading.
  template <class Fold>
  Value combine(const Team& team, const Value& mine, Fold fold) {
    slots_[static_cast<std::size_t>(team.thread)].value = mine;
    team.wait();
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
