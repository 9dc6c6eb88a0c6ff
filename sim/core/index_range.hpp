#pragma once
#include <cstddef>

namespace flatchute {

//! \brief Indices [begin, end) of grains, slabs or list rows: the part of a loop one thread of a
//! schedule takes (sim/schedule/), and all of it when one thread takes the whole loop.
struct IndexRange {
  std::size_t begin, end;
};

//! \brief A thread's grains: its range of the mobile grains and of the fixed ones (a bumpy base's,
//! which come after them), as grain indices.
struct GrainShare {
  IndexRange mobile, fixed;
};

}  // namespace flatchute
