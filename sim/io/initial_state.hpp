#pragma once
#include "core/config.hpp"
#include "core/grains.hpp"

namespace flatchute {

//! The initial state the config asks for: the paper's drop (core/initial.hpp), that drop settled at
//! rest on a level channel (initial.kind = "settled"), or a grain file (io/grain_file.hpp), with the
//! bumpy base when requested.
Grains initial_grains(const Config& c);

//! The grains of `dropped` (the bumpy base's included) after settling with gravity normal to the base
//! (θ = 0) until at rest by the run's own rule (average/steady_state.hpp), read every 0.5 time units;
//! at most 500 time units. Ids, diameters, positions and velocities are kept, the distance travelled
//! starts at 0, the contact history is not kept (a settled pack's springs hold next to nothing).
Grains settled(const Config& c, Grains dropped);

}  // namespace flatchute
