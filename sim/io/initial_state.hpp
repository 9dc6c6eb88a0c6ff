#pragma once
#include <functional>
#include <stdexcept>

#include "core/config.hpp"
#include "core/grains.hpp"

namespace flatchute {

//! \brief A stop asked while the initial state was still being made (the settling of a "settled"
//! start, minutes long): nothing of the run is written, and a new start settles again, to the same bytes.
struct StoppedBeforeStart : std::runtime_error {
  using std::runtime_error::runtime_error;
};

//! The initial state the config asks for: the paper's drop (core/initial.hpp), that drop settled at
//! rest on a level channel (initial.kind = "settled"), or a grain file (io/grain_file.hpp), with the
//! bumpy base when requested. `stop_requested`, asked between two looks at a settling pile (every
//! 0.5 time units), ends the settling with StoppedBeforeStart when it says so.
Grains initial_grains(const Config& c, const std::function<bool()>& stop_requested = {});

//! The grains of `dropped` (the bumpy base's included) after settling with gravity normal to the base
//! (θ = 0) until at rest by the run's own rule (average/steady_state.hpp), read every 0.5 time units;
//! at most 500 time units. Ids, diameters, positions and velocities are kept, the distance travelled
//! starts at 0, the contact history is not kept (a settled pack's springs hold next to nothing).
Grains settled(const Config& c, Grains dropped, const std::function<bool()>& stop_requested = {});

}  // namespace flatchute
