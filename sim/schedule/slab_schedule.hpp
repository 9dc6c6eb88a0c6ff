#pragma once
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "core/channel.hpp"
#include "core/grains.hpp"
#include "schedule/team.hpp"

namespace flatchute {

//! \brief The slabs the pair forces are summed in, and their schedule on the threads of a team.
//!
//! At each build of the list the grains are binned, by their positions then, into slabs along y at
//! least D(1+p) + skin wide. Until the next build no grain moves more than skin/2 across the flow
//! (VerletList::needs_rebuild), so two grains that touch are less than D(1+p) + skin apart in the
//! binned positions: a touching partner is in the grain's slab or a next one. A pair whose j is in the
//! slab below i's is handled by that slab, any other by i's slab: a slab writes to its own grains and
//! those of the slab above only (with a periodic y the first slab is above the last), so slabs two
//! apart never write to the same grain. Even slabs (colour 0) run first, then odd ones (colour 1).
//!
//! Each thread takes a band: a contiguous run of the even slabs (Team::slab_block, by the team's work
//! shares) and the odd ones above them. An odd slab waits only for the even slabs beside it, and of
//! these only the one above a band's top odd slab is another thread's, the next band's first, which
//! that thread does first: the threads wait for each other there only, through one flag per even slab
//! (no barrier between the colours).
class SlabSchedule {
 public:
  //! Bins the grains by `reference_y`, their positions across the flow at the neighbour list's last
  //! build, whose skin is `skin` (the slabs' number and width are set at the first binning, from the
  //! run's grains).
  void bin(const Grains& g, const std::vector<double>& reference_y, double skin, const Channel& box);
  //! Whether the grains have been binned yet.
  bool binned() const { return !mobile_before_.empty(); }

  int slabs() const { return slabs_; }
  //! Slabs of colour 0 (even) or 1 (odd).
  std::size_t slabs_of_colour(int colour) const { return static_cast<std::size_t>((slabs_ - colour + 1) / 2); }
  //! The slab next to slab s on the side of larger y (−1: none; with a periodic y the first one is
  //! above the last).
  int above(int s) const { return s + 1 < slabs_ ? s + 1 : (periodic_ ? 0 : -1); }
  //! The slab next to slab s on the side of smaller y (−1: none).
  int below(int s) const { return s > 0 ? s - 1 : (periodic_ ? slabs_ - 1 : -1); }
  //! Whether a pair of a grain binned in slab `slab_i` and one in `slab_j` is handled by the slab below
  //! (its j is there) rather than by slab_i: the rule that sums every pair in one slab only.
  bool hands_down(std::uint32_t slab_i, std::uint32_t slab_j) const {
    return slab_j == static_cast<std::uint32_t>(below(static_cast<int>(slab_i)));  // no slab −1: never
  }
  //! The slab grain i was binned in.
  std::uint32_t slab_of(std::uint32_t i) const { return slab_of_[i]; }
  const std::uint32_t* slab_of_data() const { return slab_of_.data(); }
  //! The grains of slab s, in index order: grains()[q] for q in [first(s), first(s + 1)).
  std::uint32_t first(int s) const { return slab_start_[static_cast<std::size_t>(s)]; }
  const std::vector<std::uint32_t>& grains() const { return slab_grains_; }
  //! How many mobile grains were binned below slab `s` (0 before the first binning).
  std::size_t mobile_grains_before_slab(std::size_t s) const {
    return mobile_before_.empty() ? 0 : mobile_before_[std::min(s, mobile_before_.size() - 1)];
  }

  //! This thread's slabs of one colour: begin, begin + 2, … before end.
  struct Steps {
    int begin, end;
  };
  Steps band(const Team& team, int colour) const {
    const Team::Block evens = team.slab_block(slabs_of_colour(0));
    return {colour + 2 * static_cast<int>(evens.begin), std::min(colour + 2 * static_cast<int>(evens.end), slabs_)};
  }
  //! This thread's slabs of both colours (the even ones, then the odd ones).
  using Bands = std::array<Steps, 2>;
  Bands bands(const Team& team) const { return {band(team, 0), band(team, 1)}; }
  //! One evaluation on this thread: `visit(s, above)` for each slab s of its band, the even ones,
  //! then the odd ones, each after the slab above it if that is another thread's (the work timer
  //! paused for the wait); after the band's first even slab and after each colour, `complete()` (its
  //! terms must be added then), and the first even slab announced done to the thread below.
  template <class Visit, class Complete>
  void for_each_slab(const Team& team, WorkTimer& work, Visit&& visit, Complete&& complete) const;
  //! Closes an evaluation (by one thread, while the others wait after it).
  void end_evaluation() { ++evaluation_; }
  //! Waits for a next band's slab that slept on, unrung, after it was done (Doorbell::unrung_wakeups).
  std::uint64_t unrung_wakeups() const { return bell_.unrung_wakeups(); }

 private:
  int slabs_ = 1;
  bool periodic_ = false;  //!< the slabs wrap around (periodic y, at least two of them)
  std::vector<std::uint32_t> slab_start_, slab_grains_, slab_of_, slab_fill_;
  std::vector<std::size_t> mobile_before_;  //!< mobile grains binned below each slab (slabs_ + 1)
  //! Per even slab, the last evaluation in which it was the first of a band and had added its terms:
  //! the only even slabs another thread waits for (a cache line each: the thread that raises one and
  //! the thread that waits for it are different).
  struct alignas(64) EvenSlabDone {
    std::atomic<std::uint64_t> evaluation{0};
  };
  mutable std::vector<EvenSlabDone> even_done_;  //!< raised by the threads of a const evaluation
  mutable Doorbell bell_;  //!< where a thread sleeps until the next band's first even slab is done
  std::uint64_t evaluation_ = 1;  //!< the current evaluation (from 1)
};

template <class Visit, class Complete>
void SlabSchedule::for_each_slab(const Team& team, WorkTimer& work, Visit&& visit, Complete&& complete) const {
  const Steps evens = band(team, 0);
  for (int colour = 0; colour < 2; ++colour) {
    // A band of slabs per thread, in the order of the grains (the sort is y-major), close to the
    // thread's block of grains in the other loops: the grains' cache lines seldom travel between cores.
    const Steps mine = band(team, colour);
    for (int s = mine.begin; s < mine.end; s += 2) {
      const int up = above(s);
      if (colour == 1 && up >= 0 && (up < evens.begin || up >= evens.end)) {
        // The next band's first even slab, another thread's: its terms on the grains both touch first.
        work.pause();
        team.wait_until(even_done_[static_cast<std::size_t>(up / 2)].evaluation, evaluation_, bell_);
        work.resume();
      }
      visit(s, up);
      if (colour == 0 && s == mine.begin) {
        // The slab the band below's top odd slab waits for: its terms added and announced at once.
        complete();
        std::atomic<std::uint64_t>& done = even_done_[static_cast<std::size_t>(s / 2)].evaluation;
        done.store(evaluation_, std::memory_order_release);
        bell_.ring();  // a system call only when a thread sleeps
      }
    }
    complete();
  }
}

}  // namespace flatchute
