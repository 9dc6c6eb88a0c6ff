#pragma once
#include <vector>

namespace flatchute {

//! \brief A regular (y, z) grid of cells, each a column spanning the whole period along x.
struct GridYZ {
  double width;   //!< W (D)
  double height;  //!< top of the grid (D); matter above is outside
  double dy, dz;  //!< cell sizes (D)
  bool periodic_y;
  int ny, nz;

  GridYZ(double width_, double height_, double cell, bool periodic);
  double y_centre(int j) const { return (j + 0.5) * dy; }
  double z_centre(int k) const { return (k + 0.5) * dz; }
  std::size_t index(int j, int k) const { return static_cast<std::size_t>(k) * ny + j; }
  std::size_t size() const { return static_cast<std::size_t>(ny) * nz; }
};

//! One cell's share of a grain's volume.
struct CellWeight {
  std::size_t cell;
  double volume;  //!< D³
};

//! \brief The uniform-density kernel of Serero et al. integrated over x: how much of a sphere of
//! radius r centred at (y, z) lies in each column cell (y and z bounds, all x).
//!
//! The chord 2 sqrt(r² − Δy² − Δz²) is integrated with a 6 × 6 midpoint rule per cell, then the
//! shares are scaled so that they add up to the sphere's volume 4/3 π r³ (matter is conserved
//! exactly); the parts outside the grid (below z = 0, above the top) are then dropped.
void sphere_weights(const GridYZ& grid, double y, double z, double r, std::vector<CellWeight>& out);

}  // namespace flatchute
