#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace flatchute {

//! \brief How a time step's work is split between the threads, adapted to how fast each one is.
//!
//! On the project's virtual machine one core is at times 20–30 % slower than the other for minutes;
//! with equal shares the faster thread would wait for the slower one at every barrier. Each thread
//! therefore takes a share of the grains (integration, packing, walls) and a share of the slabs of
//! each colour (pair forces), and the shares follow the threads' speeds: every `window` steps, each
//! moves half-way to the thread's share of the team's speed, a thread's speed being its share over
//! its least busy time of a step in the window (the least, so that a step in which the thread was
//! preempted does not count as slow work). Which thread does which grain or slab never changes the
//! order in which a grain receives its terms: the results are the same bytes whatever the shares.
class WorkShares {
 public:
  static constexpr int window = 200;  //!< steps between two adaptations

  //! Equal shares for `threads` threads, unless they are set for that many already.
  void start(int threads) {
    if (static_cast<int>(grains_.size()) == threads) return;
    grains_.assign(static_cast<std::size_t>(threads), 1.0 / threads), slabs_ = grains_;
    step_.assign(static_cast<std::size_t>(threads), Busy{});
    least_.assign(static_cast<std::size_t>(threads), Busy{never, never});
    steps_ = 0;
  }

  //! Sets the shares (tests: any shares give the same results); they then follow the speeds again.
  void set(const std::vector<double>& grains, const std::vector<double>& slabs) {
    start(static_cast<int>(grains.size()));
    grains_ = grains, slabs_ = slabs;
  }

  //! Thread t's part of [0, n) by the shares of the grains or of the slabs: contiguous, in thread order.
  struct Range {
    std::size_t begin, end;
  };
  Range grains(int t, std::size_t n) const { return part(grains_, t, n); }
  Range slabs(int t, std::size_t n) const { return part(slabs_, t, n); }
  //! Seconds of work (waits excluded) of thread t in the current step.
  void worked_on_grains(int t, double seconds) { step_[static_cast<std::size_t>(t)].grains += seconds; }
  void worked_on_slabs(int t, double seconds) { step_[static_cast<std::size_t>(t)].slabs += seconds; }

  //! After a step (outside a region): keeps the least busy times, and adapts the shares once a
  //! window is full. `slab_count` (of a colour) gives the slab parts actually taken.
  void end_step(std::size_t slab_count) {
    for (std::size_t t = 0; t < step_.size(); ++t) {
      least_[t].grains = std::min(least_[t].grains, step_[t].grains);
      least_[t].slabs = std::min(least_[t].slabs, step_[t].slabs);
      step_[t] = Busy{};
    }
    if (++steps_ < window) return;
    std::vector<double> taken(slabs_.size());
    for (std::size_t t = 0; t < slabs_.size(); ++t) {
      const Range r = slabs(static_cast<int>(t), slab_count);
      taken[t] = static_cast<double>(r.end - r.begin) / static_cast<double>(std::max<std::size_t>(slab_count, 1));
    }
    towards_speeds(grains_, grains_, &Busy::grains);
    towards_speeds(slabs_, taken, &Busy::slabs);
    least_.assign(least_.size(), Busy{never, never});
    steps_ = 0;
  }
  int threads() const { return static_cast<int>(grains_.size()); }
  const std::vector<double>& grain_shares() const { return grains_; }
  const std::vector<double>& slab_shares() const { return slabs_; }

 private:
  struct Busy {
    double grains = 0, slabs = 0;
  };
  static constexpr double never = std::numeric_limits<double>::infinity();

  static Range part(const std::vector<double>& shares, int t, std::size_t n) {
    // The edges are sums of the same shares in the same order: one thread's end is the next one's begin.
    double before = 0;
    for (int u = 0; u < t; ++u) before += shares[static_cast<std::size_t>(u)];
    const double upto = before + shares[static_cast<std::size_t>(t)];
    auto at = [n](double edge) { return std::min(n, static_cast<std::size_t>(std::lround(edge * static_cast<double>(n)))); };
    return {at(before), t + 1 == static_cast<int>(shares.size()) ? n : at(upto)};
  }
  void towards_speeds(std::vector<double>& shares, const std::vector<double>& taken, double Busy::*kind) const {
    std::vector<double> speed(shares.size());
    double team = 0;
    for (std::size_t t = 0; t < shares.size(); ++t) {
      const double seconds = least_[t].*kind;
      if (!(seconds > 0) || seconds == never) return;  // nothing measured: the shares stay
      speed[t] = std::max(taken[t], 1e-3) / seconds, team += speed[t];
    }
    // No thread below a quarter of an equal share: a slow spell cannot starve one for good.
    const double floor = 0.25 / static_cast<double>(shares.size());
    double sum = 0;
    for (std::size_t t = 0; t < shares.size(); ++t) sum += shares[t] = std::max(floor, 0.5 * (shares[t] + speed[t] / team));
    for (double& s : shares) s /= sum;
  }

  std::vector<double> grains_, slabs_;
  std::vector<Busy> step_, least_;
  int steps_ = 0;
};

}  // namespace flatchute
