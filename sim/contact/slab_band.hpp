#pragma once
#include <cstdint>

namespace flatchute {

//! \brief The grains binned in a range of the pair forces' slabs (PairForces), by each grain's slab.
struct SlabBand {
  const std::uint32_t* slab_of = nullptr;  //!< each grain's slab at the last binning
  std::uint32_t first = 0, end = 0;        //!< the slabs [first, end); none when equal
  bool holds(std::uint32_t grain) const { return slab_of[grain] - first < end - first; }  // unsigned: one test
};

}  // namespace flatchute
