#include "io/initial_state.hpp"

#include "core/initial.hpp"
#include "io/grain_file.hpp"

namespace flatchute {

Grains initial_grains(const Config& c) {
  Grains g = c.initial == InitialKind::drop ? drop_assembly(c) : read_grain_file(c.initial_file, c);
  if (c.base == BaseKind::bumpy) add_bumpy_base(c, g);
  return g;
}

}  // namespace flatchute
