#include "structure/bond_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace flatchute::analysis {

namespace {

//! Each grain's bonds (compressed rows): partner and unit vector from the grain to it.
struct Bonds {
  std::vector<std::size_t> start;
  std::vector<std::uint32_t> partner;
  std::vector<double> unit;  //!< 3 a bond
};

//! The cells, along one axis of `cells` cells, that hold the neighbours of a grain in cell `c`: the
//! cell and those beside it, wrapped when periodic, each once (an axis of one or two cells is all of it).
std::vector<int> axis_cells(int c, int cells, bool periodic) {
  std::vector<int> out;
  for (int o = -1; o <= 1; ++o) {
    int n = c + o;
    if (periodic) n = (n + cells) % cells;
    if (n >= 0 && n < cells && std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  return out;
}

//! The bonds of every grain: pairs closer than criteria.cutoff × (r_i + r_j), by the nearest image,
//! found through cells no narrower than the longest bond.
Bonds find_bonds(const std::vector<double>& p, const std::vector<double>& d, const Channel& box, double cutoff) {
  const std::size_t n = d.size();
  const double reach = cutoff * *std::max_element(d.begin(), d.end());
  double z_low = p[2], z_high = p[2];
  for (std::size_t i = 0; i < n; ++i) z_low = std::min(z_low, p[3 * i + 2]), z_high = std::max(z_high, p[3 * i + 2]);
  const int nx = std::max(1, static_cast<int>(box.length / reach)), ny = std::max(1, static_cast<int>(box.width / reach));
  const int nz = std::max(1, static_cast<int>((z_high - z_low) / reach));
  auto cell_of = [&](double v, double low, double span, int cells) {
    return std::clamp(static_cast<int>((v - low) / span * cells), 0, cells - 1);
  };
  std::vector<std::vector<std::uint32_t>> cell(static_cast<std::size_t>(nx) * ny * nz);
  std::vector<int> cx(n), cy(n), cz(n);
  for (std::size_t i = 0; i < n; ++i) {
    cx[i] = cell_of(p[3 * i], 0, box.length, nx), cy[i] = cell_of(p[3 * i + 1], 0, box.width, ny);
    cz[i] = cell_of(p[3 * i + 2], z_low, std::max(z_high - z_low, reach), nz);
    cell[(static_cast<std::size_t>(cz[i]) * ny + cy[i]) * nx + cx[i]].push_back(static_cast<std::uint32_t>(i));
  }
  Bonds b;
  b.start.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    for (int z : axis_cells(cz[i], nz, false))
      for (int y : axis_cells(cy[i], ny, box.periodic_y))
        for (int x : axis_cells(cx[i], nx, true))
          for (std::uint32_t j : cell[(static_cast<std::size_t>(z) * ny + y) * nx + x]) {
            if (j == i) continue;
            const double dx = box.dx(p[3 * j] - p[3 * i]), dy = box.dy(p[3 * j + 1] - p[3 * i + 1]);
            const double dz = p[3 * j + 2] - p[3 * i + 2];
            const double r = std::sqrt(dx * dx + dy * dy + dz * dz), bond = 0.5 * cutoff * (d[i] + d[j]);
            if (r >= bond || r == 0) continue;
            b.partner.push_back(j), b.unit.insert(b.unit.end(), {dx / r, dy / r, dz / r});
          }
    b.start.push_back(b.partner.size());
  }
  return b;
}

//! S(i, j) = Σ_a Σ_b P6(û_ia · û_jb), over the bonds of i and of j.
double coherence_sum(const Bonds& b, std::size_t i, std::size_t j) {
  double s = 0;
  for (std::size_t a = b.start[i]; a < b.start[i + 1]; ++a)
    for (std::size_t c = b.start[j]; c < b.start[j + 1]; ++c) {
      const double* u = &b.unit[3 * a];
      const double* v = &b.unit[3 * c];
      s += legendre_p6(u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
    }
  return s;
}

}  // namespace

BondOrder bond_order(const std::vector<double>& position, const std::vector<double>& diameter, const Channel& box,
                     const BondOrderCriteria& criteria) {
  const std::size_t n = diameter.size();
  if (position.size() != 3 * n) throw std::invalid_argument("bond_order: positions must be N × 3 for N diameters");
  BondOrder out{std::vector<int>(n), std::vector<double>(n), std::vector<int>(n), std::vector<char>(n)};
  if (n == 0) return out;
  const Bonds b = find_bonds(position, diameter, box, criteria.cutoff);
  std::vector<double> self(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.neighbours[i] = static_cast<int>(b.start[i + 1] - b.start[i]);
    self[i] = coherence_sum(b, i, i);
    out.q6[i] = out.neighbours[i] ? std::sqrt(self[i]) / out.neighbours[i] : 0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t a = b.start[i]; a < b.start[i + 1]; ++a) {
      const std::size_t j = b.partner[a];
      if (j < i) continue;  // each bond once; it counts for both grains
      const double d6 = coherence_sum(b, i, j) / std::sqrt(self[i] * self[j]);
      if (d6 > criteria.coherence) ++out.solid_bonds[i], ++out.solid_bonds[j];
    }
  }
  for (std::size_t i = 0; i < n; ++i) out.crystal_like[i] = out.solid_bonds[i] >= criteria.solid_bonds;
  return out;
}

}  // namespace flatchute::analysis
