#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/index_range.hpp"

namespace flatchute {

//! \brief How a time step's work is split between the threads, adapted to how fast each one is.
//!
//! Each thread takes a band of the slabs of each colour (pair forces) by its share, and the mobile
//! grains binned in its slabs (integration, packing, walls): with the grains in y-major order, a
//! thread then integrates the grains it computes the pair forces of, and the two cores exchange only
//! the cache lines of the grains along the bands' edges (with a split of their own, the grains' and the
//! slabs' edges would lie apart, and the cores would exchange the lines in between at every step).
//!
//! Virtual cores can run at unequal speeds for minutes; with equal shares the faster thread would wait
//! for the slower one at every barrier. So the shares
//! follow the threads' speeds: every `window` steps, each moves half-way to the thread's share of the
//! team's speed, a thread's speed being the part of the slabs it took over its median busy time of a
//! step in the window (the median, so that a step in which the thread was preempted does not count as
//! slow work; the least would rate a core whose steps' times spread wider faster than it mostly is).
//! Which thread does which grain or slab never
//! changes the order in which a grain receives its terms: the results are the same bytes whatever
//! the shares.
class WorkShares {
 public:
  static constexpr int window = 200;  //!< steps between two adaptations

  //! Equal shares for `threads` threads, unless they are set for that many already.
  void start(int threads) {
    if (static_cast<int>(shares_.size()) == threads) return;
    shares_.assign(static_cast<std::size_t>(threads), 1.0 / threads);
    times_.assign(static_cast<std::size_t>(threads), ThreadTimes{});
    for (ThreadTimes& t : times_) t.window_steps.resize(window);
    grain_edges_.clear();
    steps_ = 0;
  }

  //! Sets the shares (tests: any shares give the same results); they then follow the speeds again.
  void set(const std::vector<double>& shares) {
    start(static_cast<int>(shares.size()));
    shares_ = shares;
  }

  //! Thread t's part of [0, n) slabs of a colour, or of n grains: contiguous, in thread order.
  using Range = IndexRange;
  Range slabs(int t, std::size_t n) const { return part(shares_, t, n); }
  //! For the n grains of the last follow_slabs, thread t's grains there; for other counts (the
  //! fixed grains of a bumpy base), by the shares.
  Range grains(int t, std::size_t n) const {
    if (n == edges_for_ && !grain_edges_.empty())
      return {grain_edges_[static_cast<std::size_t>(t)], grain_edges_[static_cast<std::size_t>(t) + 1]};
    return part(shares_, t, n);
  }
  //! The blocks of `n` grains from now on: thread t's (t ≥ 1) starts at `first_grain(t)`, the first
  //! of the grains binned in its slabs (non-decreasing in t, at most n); thread 0's at 0.
  template <class FirstGrain>
  void follow_slabs(std::size_t n, FirstGrain first_grain) {
    edges_for_ = n;
    grain_edges_.resize(shares_.size() + 1);
    grain_edges_.front() = 0, grain_edges_.back() = n;
    for (std::size_t t = 1; t < shares_.size(); ++t) grain_edges_[t] = std::min(n, first_grain(static_cast<int>(t)));
  }
  //! Seconds of work (waits excluded) of thread t in the current step.
  void worked(int t, double seconds) {
    ThreadTimes& mine = times_[static_cast<std::size_t>(t)];
    mine.step += seconds, mine.busy += seconds;
  }
  //! Each thread's seconds of work in the stages the shares split, since they were started for this
  //! many threads (for --profile: what a thread did not spend there, it spent waiting, in the list
  //! builds and reorderings, or in the leader's serial pieces).
  std::vector<double> busy() const {
    std::vector<double> seconds;
    for (const ThreadTimes& t : times_) seconds.push_back(t.busy);
    return seconds;
  }

  //! After a step, with the other threads waiting: keeps the busy times, and adapts the shares once
  //! a window is full. `slab_count` (of a colour) gives the slab parts actually taken.
  void end_step(std::size_t slab_count) {
    for (ThreadTimes& t : times_) t.window_steps[static_cast<std::size_t>(steps_)] = t.step, t.step = 0;
    if (++steps_ < window) return;
    towards_speeds(slab_count);
    steps_ = 0;
  }
  int threads() const { return static_cast<int>(shares_.size()); }
  const std::vector<double>& shares() const { return shares_; }

 private:
  void towards_speeds(std::size_t slab_count) {
    std::vector<double> speed(shares_.size());
    double team = 0;
    for (std::size_t t = 0; t < shares_.size(); ++t) {
      std::vector<double>& steps = times_[t].window_steps;
      std::nth_element(steps.begin(), steps.begin() + window / 2, steps.end());
      const double typical = steps[window / 2];
      if (!(typical > 0)) return;  // nothing measured: the shares stay
      const Range r = slabs(static_cast<int>(t), slab_count);
      const double taken = static_cast<double>(r.end - r.begin) / static_cast<double>(std::max<std::size_t>(slab_count, 1));
      speed[t] = std::max(taken, 1e-3) / typical, team += speed[t];
    }
    // No thread below a quarter of an equal share: a slow spell cannot starve one for good.
    const double floor = 0.25 / static_cast<double>(shares_.size());
    double sum = 0;
    for (std::size_t t = 0; t < shares_.size(); ++t) sum += shares_[t] = std::max(floor, 0.5 * (shares_[t] + speed[t] / team));
    for (double& s : shares_) s /= sum;
  }
  static Range part(const std::vector<double>& shares, int t, std::size_t n) {
    // The edges are sums of the same shares in the same order: one thread's end is the next one's begin.
    double before = 0;
    for (int u = 0; u < t; ++u) before += shares[static_cast<std::size_t>(u)];
    const double upto = before + shares[static_cast<std::size_t>(t)];
    auto at = [n](double edge) { return std::min(n, static_cast<std::size_t>(std::lround(edge * static_cast<double>(n)))); };
    return {at(before), t + 1 == static_cast<int>(shares.size()) ? n : at(upto)};
  }

  std::vector<double> shares_;
  //! A thread's busy seconds: in the current step, in each step of the window, since the start. A
  //! cache line each: every thread adds to its own after each stage, while the others read the shares.
  struct alignas(64) ThreadTimes {
    double step = 0, busy = 0;
    std::vector<double> window_steps;
  };
  std::vector<ThreadTimes> times_;
  std::size_t edges_for_ = 0;
  std::vector<std::size_t> grain_edges_;
  int steps_ = 0;
};

}  // namespace flatchute
