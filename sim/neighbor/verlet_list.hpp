#pragma once
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/channel.hpp"
#include "core/contact_history.hpp"
#include "core/grains.hpp"
#include "core/index_range.hpp"
#include "core/vec3.hpp"
#include "neighbor/displacement_range.hpp"

namespace flatchute {

//! \brief Half Verlet list built from a cell list: the pairs, in rows, and their builds.
//!
//! Pairs (i, j) with i < j and distance < r_i + r_j + skin; row i lists its partners by ascending j.
//! A build runs in phases that a schedule of threads shares (ContactList::rebuild gives their order).
class PairList {
 public:
  std::vector<std::uint32_t> row_start;  //!< pairs of grain i: [row_start[i], row_start[i+1])
  std::vector<std::uint32_t> partner;    //!< j of each pair

  //! What one of the threads sharing a build takes of it: its slot (its own buffer) among `threads`,
  //! its block of the grains and of the old list's rows.
  struct BuildShare {
    int slot, threads;
    IndexRange grains, old_rows;
  };
  //! The whole of a build, for one thread.
  BuildShare whole(const Grains& g) const { return {0, 1, {0, g.size()}, {0, row_count()}}; }
  //! The rows of the list now (one a grain; none before the first build).
  std::size_t row_count() const { return row_start.empty() ? 0 : row_start.size() - 1; }
  //! True once two grains may have come closer by more than the skin since the last build: some grain
  //! has moved more than half the skin relative to the flow's mean displacement along x.
  bool needs_rebuild(const Grains& g, const Channel& box) const;
  //! The same from the displacements since the build, found by the caller's own pass over the grains.
  bool needs_rebuild(const DisplacementRange& moved) const;
  std::size_t pair_count() const { return partner.size(); }
  double skin() const { return skin_; }
  //! The positions the list was last built at (D): the next build comes once a grain is skin/2 away.
  const std::vector<double>& reference_x() const { return x_ref_; }
  const std::vector<double>& reference_y() const { return y_ref_; }
  const std::vector<double>& reference_z() const { return z_ref_; }
  //! Counts the builds: a change tells a user of the list that the reference positions moved.
  std::uint64_t generation() const { return generation_; }
  //! Index of pair (i, j), i < j, or -1 when it is not listed.
  std::int64_t find(std::uint32_t i, std::uint32_t j) const { return pair_index(row_start, partner, i, j); }

 protected:
  double skin_ = 0;
  // The build's working storage (release_build_storage): the new rows.
  std::vector<std::uint32_t> new_row_start_, new_partner_;
  std::vector<std::uint32_t> new_index_;  //!< after a reordering: the index each grain had is now this

  //! Index of pair (i, j), i < j, in the rows `row_start`, `partner`, or -1 when it is not listed.
  static std::int64_t pair_index(const std::vector<std::uint32_t>& row_start, const std::vector<std::uint32_t>& partner,
                                 std::uint32_t i, std::uint32_t j);
  // A build, phase by phase: the cell grid, the rows of pairs, the new rows joined and placed.
  //! Sorts the grains into the cell grid (counting sort; their positions and diameters in cell order).
  void sort_into_cells(const Grains& g, const Channel& box, int threads);
  //! The rows of the grains `block` into slot `slot`'s own buffer.
  void list_rows(const Grains& g, const Channel& box, int slot, IndexRange block);
  //! Where the slots' rows go in the new list (one thread), and room for where each grain has gone
  //! when `reindex` (a reordering with history to carry).
  void join_rows(bool reindex);
  //! Slot `slot`'s rows moved into place, in grain order; after a reordering, where each of its
  //! grains has gone. Returns the new pairs it placed.
  IndexRange place_rows(int slot, bool reindex, const std::vector<std::uint32_t>* previous_index);
  //! The new rows in place of the old ones, built at the grains' positions now (one thread).
  void adopt_rows(const Grains& g);
  //! Frees the build's working storage of the rows.
  void release_row_storage();

 private:
  std::vector<double> x_ref_, y_ref_, z_ref_;
  std::uint64_t generation_ = 0;
  //! The cell grid of the last build: cells at least d_max + skin wide (D).
  struct Grid {
    double cut;
    int nx, ny, nz;
  };
  Grid grid_{};
  // Reused between builds, so that a build allocates nothing (fresh pages are faulted in one by one:
  // allocated at every build, these would cost a large part of the build).
  std::vector<std::uint32_t> cell_of_, cell_start_, cell_grains_;
  std::vector<double> cell_x_, cell_y_, cell_z_, cell_d_;  //!< the positions and diameters in cell order
  //! A thread's rows of a build, those of grains [first, end): the first `count` partners. A cache
  //! line each: with the threads' records on one line, the rows took 1.4 times as long a grain on 2
  //! threads as on one (docs/performance.md).
  struct alignas(64) ThreadRows {
    std::vector<std::uint32_t> partner;
    std::size_t count = 0;
    std::uint32_t first = 0, end = 0;
  };
  std::vector<ThreadRows> thread_rows_;  //!< reused between builds

  //! The neighbour cells of one cell as runs of consecutive cells along x (one run a row unless it
  //! wraps): each run's grains are contiguous in cell order.
  struct CellRuns {
    struct Run {
      std::uint32_t begin, end;
      std::uint32_t cell_end[3];  //!< where each of its cells ends
      int cells;
    };
    Run run[27];
    int count = 0;
    std::size_t candidates = 0;  //!< grains in all the runs
  };
  CellRuns neighbour_runs(std::uint32_t cell, bool periodic_y) const;
  //! Grain i's row, from the candidates of `runs`, written from `row[row_begin]` on: returns its end.
  std::size_t list_row(std::uint32_t i, const CellRuns& runs, const Grains& g, const Channel& box, std::uint32_t* row,
                       std::size_t row_begin) const;
};

//! \brief The pair list with each pair's contact state stored alongside: its law's `History` (a
//! record of ContactHistory's shape) and whether it touched at the last force evaluation. A build
//! keeps the state of every pair that stays listed.
template <class History>
class ContactList : public PairList {
 public:
  std::vector<History> history;        //!< each pair's history (the paper's law: its tangential spring)
  std::vector<std::uint8_t> touching;  //!< 1 if the pair was in contact at the last evaluation

  //! Rebuilds the pairs by the calling thread, with skin `skin`. After the grains have been
  //! reordered, `previous_index[i]` is the index grain i had when the list was last built.
  void build(const Grains& g, const Channel& box, double skin,
             const std::vector<std::uint32_t>* previous_index = nullptr) {
    skin_ = skin;
    rebuild(g, box, whole(g), previous_index, [] {}, [](auto&& work) { work(); });
  }
  //! The same with the skin of the last build, by each thread of a schedule with its `share`
  //! (integrate/simulation.cpp): `meet()` returns once every one of them has called it, `once(work)`
  //! has one of them call work() while the others wait. Returns when the new list is complete.
  template <class Meet, class Once>
  void rebuild(const Grains& g, const Channel& box, const BuildShare& share,
               const std::vector<std::uint32_t>* previous_index, Meet&& meet, Once&& once) {
    // Read before the first meeting: the last `once` replaces the list.
    const bool carry_over = row_start.size() == g.size() + 1, reordered = previous_index != nullptr;
    once([&] { sort_into_cells(g, box, share.threads); });
    list_rows(g, box, share.slot, share.grains);
    meet();
    once([&] {
      join_rows(carry_over && reordered);
      // Sized only: every thread writes all of its pairs' entries (place).
      new_history_.resize(new_partner_.size()), new_touching_.resize(new_partner_.size());
    });
    place(share.slot, carry_over, previous_index);
    meet();
    if (carry_over) carry_history(share.old_rows, reordered);
    meet();
    once([&] {
      adopt_rows(g);
      history.swap(new_history_), touching.swap(new_touching_);
    });
  }
  //! Frees the storage a build keeps for the next one (≈ 180 B a grain in a dense pack): a run
  //! calls it before writing its outputs, the peak of its memory. The next build allocates it again.
  void release_build_storage() {
    release_row_storage();
    std::vector<History>().swap(new_history_), std::vector<std::uint8_t>().swap(new_touching_);
  }

 private:
  std::vector<History> new_history_;
  std::vector<std::uint8_t> new_touching_;

  //! Slot `slot`'s rows into place with no contact state yet.
  void place(int slot, bool carry_over, const std::vector<std::uint32_t>* previous_index) {
    const IndexRange pairs = place_rows(slot, carry_over && previous_index, previous_index);
    std::fill(new_history_.begin() + pairs.begin, new_history_.begin() + pairs.end, History{});
    std::fill(new_touching_.begin() + pairs.begin, new_touching_.begin() + pairs.end, std::uint8_t{0});
  }
  //! The contact state of the old pairs of rows `old_rows` that are listed again.
  void carry_history(IndexRange old_rows, bool reordered) {
    // Each thread carries the state of the old pairs of its block of old rows (any split would do)
    // that have one: the pairs that touched at the last evaluation (a pair that does not touch has no
    // history, tests aside), far fewer than the listed ones. Two old pairs are never the same new
    // pair: no thread writes another's.
    for (auto a = static_cast<std::uint32_t>(old_rows.begin); a < old_rows.end; ++a)
      for (std::uint32_t k = row_start[a]; k < row_start[a + 1]; ++k) {
        if (touching[k] == 0 && history[k].empty()) continue;
        std::uint32_t i = reordered ? new_index_[a] : a, j = reordered ? new_index_[partner[k]] : partner[k];
        const bool swapped = i > j;
        if (swapped) std::swap(i, j);
        if (const std::int64_t now = pair_index(new_row_start_, new_partner_, i, j); now >= 0)
          new_history_[now] = swapped ? history[k].swapped() : history[k], new_touching_[now] = touching[k];
      }
  }
};

//! The neighbour list of the paper's law.
using VerletList = ContactList<ContactHistory>;

//! Every pair within r_i + r_j + skin by an O(N²) search: the reference the cell-list build is tested against.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Grains& g, const Channel& box, double skin);

}  // namespace flatchute
