#include "neighbor/verlet_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>


namespace flatchute {
namespace {

// Cells above this many rows share the top row: the dilute ballistic layer can climb
// arbitrarily high without the grid (and memory) following it.
constexpr int max_cell_rows_z = 64;

//! Whether grains of diameters d_i and d_j, with j at (dx, dy, dz) from i (nearest image), are closer
//! than r_i + r_j + skin.
[[gnu::always_inline]] inline bool within_reach(double dx, double dy, double dz, double di, double dj, double skin) {
  const double reach = 0.5 * (di + dj) + skin;
  return dx * dx + dy * dy + dz * dz < reach * reach;
}

//! Two fixed base grains never interact.
bool both_fixed(const Grains& g, std::uint32_t i, std::uint32_t j) { return (i >= g.mobile_count) & (j >= g.mobile_count); }

//! Whether pair (i, j) belongs in the list: closer than r_i + r_j + skin, and not two fixed base grains.
bool listed(const Grains& g, const Channel& box, std::uint32_t i, std::uint32_t j, double skin) {
  return !both_fixed(g, i, j) && within_reach(box.dx(g.x[j] - g.x[i]), box.dy(g.y[j] - g.y[i]), g.z[j] - g.z[i],
                                              g.diameter[i], g.diameter[j], skin);
}

//! Candidates the build tests in one vectorised loop (their verdicts fit on the stack).
constexpr std::uint32_t reach_chunk = 64;

//! The distinct cells next to cell i along one axis (itself included), ascending; fewer than 3 when
//! the axis is short.
struct Adjacent {
  int index[3];
  int count = 0;
};
Adjacent adjacent(int i, int n, bool periodic) {
  Adjacent a;
  for (int d = -1; d <= 1; ++d) {
    int j = i + d;
    if (periodic) j = (j + n) % n;
    else if (j < 0 || j >= n) continue;
    if (std::find(a.index, a.index + a.count, j) == a.index + a.count) a.index[a.count++] = j;
  }
  // Only a wrap leaves them out of order: i = 0 gives n − 1, 0, 1.
  std::rotate(a.index, std::min_element(a.index, a.index + a.count), a.index + a.count);
  return a;
}

}  // namespace

std::int64_t PairList::pair_index(const std::vector<std::uint32_t>& row_start,
                                  const std::vector<std::uint32_t>& partner, std::uint32_t i, std::uint32_t j) {
  if (i + 1 >= row_start.size()) return -1;
  auto begin = partner.begin() + row_start[i], end = partner.begin() + row_start[i + 1];
  auto it = std::lower_bound(begin, end, j);
  return it != end && *it == j ? it - partner.begin() : -1;
}

void PairList::sort_into_cells(const Grains& g, const Channel& box, int threads) {
  const std::uint32_t n = static_cast<std::uint32_t>(g.size());
  ++generation_;
  double d_max = 0, z_max = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    d_max = std::max(d_max, g.diameter[i]);
    z_max = std::max(z_max, g.z[i]);
  }
  Grid& c = grid_;
  c.cut = d_max + skin_;
  c.nx = std::max(1, static_cast<int>(box.length / c.cut));
  c.ny = std::max(1, static_cast<int>(box.width / c.cut));
  c.nz = std::clamp(static_cast<int>(z_max / c.cut) + 1, 1, max_cell_rows_z);
  const double cx = box.length / c.nx, cy = box.width / c.ny;
  auto index = [](double v, double size, int count) { return std::clamp(static_cast<int>(std::floor(v / size)), 0, count - 1); };
  // Counting sort of the grains by cell: cell_grains_ holds each cell's grains in ascending index.
  const std::size_t cells = static_cast<std::size_t>(c.nx) * c.ny * c.nz;
  cell_of_.resize(n);
  cell_start_.assign(cells + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    cell_of_[i] = (index(g.z[i], c.cut, c.nz) * c.ny + index(g.y[i], cy, c.ny)) * c.nx + index(g.x[i], cx, c.nx);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t k = 0; k < cells; ++k) cell_start_[k + 1] += cell_start_[k];
  cell_grains_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) cell_grains_[fill[cell_of_[i]]++] = i;
  // The grains' positions and diameters in cell order: the candidates of a row of cells are
  // contiguous, and their distances are found by a vectorised loop.
  cell_x_.resize(n), cell_y_.resize(n), cell_z_.resize(n), cell_d_.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t j = cell_grains_[k];
    cell_x_[k] = g.x[j], cell_y_[k] = g.y[j], cell_z_[k] = g.z[j], cell_d_[k] = g.diameter[j];
  }
  new_row_start_.assign(n + 1, 0);
  thread_rows_.resize(static_cast<std::size_t>(threads));
}

PairList::CellRuns PairList::neighbour_runs(std::uint32_t cell, bool periodic_y) const {
  const Grid& c = grid_;
  const int ix = static_cast<int>(cell) % c.nx, iy = (static_cast<int>(cell) / c.nx) % c.ny,
            iz = static_cast<int>(cell) / (c.nx * c.ny);
  const Adjacent ax = adjacent(ix, c.nx, true), ay = adjacent(iy, c.ny, periodic_y), az = adjacent(iz, c.nz, false);
  CellRuns r;
  for (int a = 0; a < az.count; ++a)
    for (int b = 0; b < ay.count; ++b)
      for (int e = 0; e < ax.count; ++e) {
        const std::size_t k = (static_cast<std::size_t>(az.index[a]) * c.ny + ay.index[b]) * c.nx + ax.index[e];
        const std::uint32_t begin = cell_start_[k], end = cell_start_[k + 1];
        r.candidates += end - begin;
        if (e > 0 && ax.index[e] == ax.index[e - 1] + 1) {
          CellRuns::Run& run = r.run[r.count - 1];
          run.end = run.cell_end[run.cells++] = end;
        } else {
          r.run[r.count++] = CellRuns::Run{begin, end, {end}, 1};
        }
      }
  return r;
}

std::size_t PairList::list_row(std::uint32_t i, const CellRuns& runs, const Grains& g, const Channel& box,
                                 std::uint32_t* row, std::size_t row_begin) const {
  // Every candidate written, the listed ones kept: no branch on the distance.
  std::size_t count = row_begin;
  const double xi = g.x[i], yi = g.y[i], zi = g.z[i], di = g.diameter[i];
  const double length = box.length, width = box.width, skin = skin_;
  const bool periodic_y = box.periodic_y;
  const double *__restrict cx = cell_x_.data(), *__restrict cy = cell_y_.data(), *__restrict cz = cell_z_.data(),
               *__restrict cd = cell_d_.data();
  for (int q = 0; q < runs.count; ++q) {
    const CellRuns::Run& run = runs.run[q];
    // A cell's grains are in ascending index: the leading cells of a run whose last grain is not
    // after i hold no partner of i's row. In the spatial order (y-major, like the cells' rows) that
    // is most cells on the side of smaller y.
    std::uint32_t start = run.begin;
    for (int e = 0; e < run.cells; ++e) {
      const std::uint32_t cell_end = run.cell_end[e];
      if (cell_end > start && cell_grains_[cell_end - 1] > i) break;
      start = cell_end;
    }
    for (std::uint32_t from = start; from < run.end; from += reach_chunk) {
      const std::uint32_t to = std::min(run.end, from + reach_chunk);
      // 64-bit verdicts: the loop then runs as many lanes as it has doubles.
      std::int64_t near[reach_chunk];
#pragma omp simd
      for (std::uint32_t k = from; k < to; ++k) {
        const double dy = cy[k] - yi;
        near[k - from] = within_reach(Channel::nearest(cx[k] - xi, length), periodic_y ? Channel::nearest(dy, width) : dy,
                                      cz[k] - zi, di, cd[k], skin);
      }
      for (std::uint32_t k = from; k < to; ++k) {
        const std::uint32_t j = cell_grains_[k];
        row[count] = j;
        count += static_cast<std::size_t>((near[k - from] != 0) & (j > i) & !both_fixed(g, i, j));
      }
    }
  }
  std::sort(row + row_begin, row + count);
  return count;
}

void PairList::list_rows(const Grains& g, const Channel& box, int slot, IndexRange block) {
  // Each thread takes its block of grains (the schedule's, which follows the threads' speeds and holds
  // the grains the thread integrates) and keeps its rows in its own buffer; the buffers, joined in
  // slot order, are the rows in grain order. The count in a local, written to the slot's record
  // once: the rows' stores could alias the record's fields, which would then go to memory at every row.
  ThreadRows& mine = thread_rows_[static_cast<std::size_t>(slot)];
  std::vector<std::uint32_t>& buffer = mine.partner;
  std::size_t row_end = 0;
  // Grains in the spatial order often share a cell with the one before, and then its runs.
  CellRuns runs;
  std::uint32_t runs_cell = std::numeric_limits<std::uint32_t>::max();
  for (auto i = static_cast<std::uint32_t>(block.begin); i < block.end; ++i) {
    const std::size_t row_begin = row_end;
    if (cell_of_[i] != runs_cell) runs_cell = cell_of_[i], runs = neighbour_runs(runs_cell, box.periodic_y);
    if (buffer.size() < row_begin + runs.candidates)
      buffer.resize((row_begin + runs.candidates) * 5 / 4);  // grows by a quarter: the buffer is kept
    row_end = list_row(i, runs, g, box, buffer.data(), row_begin);
    new_row_start_[i + 1] = static_cast<std::uint32_t>(row_end - row_begin);
  }
  mine.count = row_end, mine.first = static_cast<std::uint32_t>(block.begin), mine.end = static_cast<std::uint32_t>(block.end);
}

void PairList::join_rows(bool reindex) {
  const auto n = static_cast<std::uint32_t>(new_row_start_.size() - 1);
  for (std::uint32_t i = 0; i < n; ++i) new_row_start_[i + 1] += new_row_start_[i];
  // Sized only: every thread writes all of its rows' entries (place_rows).
  new_partner_.resize(new_row_start_[n]);
  if (reindex) new_index_.resize(n);
}

IndexRange PairList::place_rows(int slot, bool reindex, const std::vector<std::uint32_t>* previous_index) {
  // Each thread moves its rows into place, and notes where its grains have gone.
  const ThreadRows& mine = thread_rows_[static_cast<std::size_t>(slot)];
  if (mine.first >= mine.end) return {0, 0};
  const std::uint32_t begin = new_row_start_[mine.first], end = new_row_start_[mine.end];
  std::copy(mine.partner.begin(), mine.partner.begin() + static_cast<std::ptrdiff_t>(mine.count),
            new_partner_.begin() + begin);
  if (reindex)
    for (std::uint32_t i = mine.first; i < mine.end; ++i) new_index_[(*previous_index)[i]] = i;
  return {begin, end};
}

void PairList::adopt_rows(const Grains& g) {
  row_start.swap(new_row_start_);
  partner.swap(new_partner_);
  x_ref_ = g.x, y_ref_ = g.y, z_ref_ = g.z;
}

void PairList::release_row_storage() {
  auto release = [](auto& v) { std::remove_reference_t<decltype(v)>().swap(v); };
  release(new_row_start_), release(new_partner_);
  release(cell_x_), release(cell_y_), release(cell_z_), release(cell_d_), release(new_index_);
}

bool PairList::needs_rebuild(const Grains& g, const Channel& box) const {
  if (x_ref_.size() != g.size()) return true;
  const long n = static_cast<long>(g.size());
  const double *x = g.x.data(), *y = g.y.data(), *z = g.z.data();
  const double *x0 = x_ref_.data(), *y0 = y_ref_.data(), *z0 = z_ref_.data();
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest, across2 = 0;
#pragma omp parallel for simd schedule(static) reduction(min : lowest) reduction(max : highest, across2)
  for (long i = 0; i < n; ++i) {
    const double dx = box.dx(x[i] - x0[i]), dy = box.dy(y[i] - y0[i]), dz = z[i] - z0[i];
    lowest = std::min(lowest, dx), highest = std::max(highest, dx);
    across2 = std::max(across2, dy * dy + dz * dz);
  }
  return needs_rebuild(DisplacementRange{lowest, highest, across2});
}

bool PairList::needs_rebuild(const DisplacementRange& moved) const {
  // Fixed grains (d = 0) are in the range too: the bound covers pairs with a base grain.
  return moved.drift2() > 0.25 * skin_ * skin_;
}


std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Grains& g, const Channel& box,
                                                                       double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  const auto n = static_cast<std::uint32_t>(g.size());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (listed(g, box, i, j, skin)) out.emplace_back(i, j);
  return out;
}

}  // namespace flatchute
