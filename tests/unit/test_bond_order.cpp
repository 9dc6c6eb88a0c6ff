// The local order (Steinhardt q6, ten Wolde-Frenkel criterion) against closed forms and a brute-force search.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "structure/bond_order.hpp"

using namespace flatchute;
using namespace flatchute::analysis;

namespace {

//! Grains of diameter 1 at contact on a close-packed lattice: fcc (stacking ABC) or hcp (ABAB), layers of
//! `side` × `side` triangular cells in a box periodic along x and y, `layers` of them along z.
struct Lattice {
  std::vector<double> position, diameter;
  Channel box;
};
Lattice close_packed(int side, int layers, bool fcc) {
  const double row = std::sqrt(3.0) / 2, layer = std::sqrt(2.0 / 3.0);
  Lattice l{{}, {}, {static_cast<double>(side), side * row, true}};
  for (int k = 0; k < layers; ++k) {
    const int stack = fcc ? k % 3 : k % 2;  // A, B, C: shifted by a third of a cell's diagonal
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const double x = i + 0.5 * (j % 2) + 0.5 * stack, y = (j + stack / 3.0) * row;
        l.position.insert(l.position.end(), {std::fmod(x, side), std::fmod(y, side * row), 1 + k * layer});
        l.diameter.push_back(1);
      }
  }
  return l;
}

}  // namespace

TEST_CASE("P6 is the Legendre polynomial of degree 6", "[bond_order]") {
  CHECK(legendre_p6(1) == Approx(1));
  CHECK(legendre_p6(-1) == Approx(1));
  CHECK(legendre_p6(0) == Approx(-5.0 / 16));
  CHECK(legendre_p6(0.5) == Approx(331.0 / 1024));  // scipy.special.eval_legendre(6, 0.5)
}

TEST_CASE("Grains inside fcc and hcp close packings have their closed-form q6 and are crystal-like", "[bond_order]") {
  const bool fcc = GENERATE(true, false);
  const Lattice l = close_packed(6, 6, fcc);  // an even number of rows: the triangular layer is periodic
  const BondOrder b = bond_order(l.position, l.diameter, l.box);
  int inner = 0;
  for (std::size_t i = 0; i < l.diameter.size(); ++i) {
    const int layer = static_cast<int>(i / 36);
    if (layer == 0 || layer == 5) {
      CHECK(b.neighbours[i] == 9);  // a surface layer: six in its plane, three below or above
      continue;
    }
    ++inner;
    CHECK(b.neighbours[i] == 12);
    // Steinhardt, Nelson & Ronchetti, Phys. Rev. B 28, 784 (1983): 0.5745 (fcc), 0.4848 (hcp).
    CHECK(b.q6[i] == Approx(fcc ? 0.57452 : 0.48476).epsilon(1e-4));
    CHECK(b.solid_bonds[i] == 12);
    CHECK(b.crystal_like[i]);
  }
  CHECK(inner == 4 * 36);
}

TEST_CASE("Grains placed at random are not crystal-like, and their neighbours are a brute-force search's", "[bond_order]") {
  // A gas at packing fraction ~0.3 in the channel's geometry (periodic x, side walls), diameters 0.9–1.1.
  std::mt19937_64 draw(7);  // raw output only: the same numbers with every standard library
  auto uniform = [&] { return static_cast<double>(draw() >> 11) * 0x1p-53; };
  const Channel box{12, 8, false};
  std::vector<double> p, d;
  for (int i = 0; i < 600; ++i) {
    p.insert(p.end(), {box.length * uniform(), box.width * uniform(), 10 * uniform()});
    d.push_back(0.9 + 0.2 * uniform());
  }
  const BondOrderCriteria criteria;
  const BondOrder b = bond_order(p, d, box, criteria);
  int crystal = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    int brute = 0;
    for (std::size_t j = 0; j < d.size(); ++j) {
      const double dx = box.dx(p[3 * j] - p[3 * i]), dy = box.dy(p[3 * j + 1] - p[3 * i + 1]),
                   dz = p[3 * j + 2] - p[3 * i + 2];
      brute += j != i && std::sqrt(dx * dx + dy * dy + dz * dz) < 0.5 * criteria.cutoff * (d[i] + d[j]);
    }
    CHECK(b.neighbours[i] == brute);
    crystal += b.crystal_like[i];
  }
  CHECK(crystal == 0);
}

TEST_CASE("A grain's q6 does not depend on how its neighbourhood is turned", "[bond_order]") {
  // The twelve fcc neighbours of a grain at the centre of a large box, turned about an oblique axis.
  std::vector<double> p{20, 20, 20}, d{1};
  const double c = std::cos(0.7), s = std::sin(0.7), h = 1 / std::sqrt(2.0);
  for (int a = 0; a < 3; ++a)
    for (int sa : {-1, 1})
      for (int sb : {-1, 1}) {
        double v[3] = {0, 0, 0};
        v[a] = sa * h, v[(a + 1) % 3] = sb * h;
        // About z by 0.7, then about x by 0.7.
        const double x = c * v[0] - s * v[1], y = s * v[0] + c * v[1], z = v[2];
        p.insert(p.end(), {20 + x, 20 + c * y - s * z, 20 + s * y + c * z});
        d.push_back(1);
      }
  const BondOrder b = bond_order(p, d, Channel{40, 40, true});
  CHECK(b.neighbours[0] == 12);
  CHECK(b.q6[0] == Approx(0.57452).epsilon(1e-4));
}
