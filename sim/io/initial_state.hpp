#pragma once
#include <functional>
#include <cstdint>
#include <stdexcept>
#include <string>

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
//! `what` names the setting that asked for it in the progress lines and errors, `instead` what to use
//! when the pile does not come to rest.
Grains settled(const Config& c, Grains dropped, const std::function<bool()>& stop_requested = {},
               const std::string& what = "initial.kind = \"settled\"",
               const std::string& instead = "use initial.kind = \"drop\"");

//! \brief geometry.base = "bumpy_random": fixed grains taken from the bottom of a settled random pack.
//!
//! A drop of H̃ = 2 with the run's diameters and channel, drawn with its own seed (the run's seed
//! xor random_base_salt, so that its grains are not the run's first ones), settled at θ = 0 on the
//! flat base (settled); the grains whose lowest point is within 0.05 D of the plane are fixed, with
//! their centres moved onto it (z = 0, as the lattice bases' are); the rest of the pack is dropped.
//! Ids follow the mobile grains', in the pack's id order (docs/model.md).
void add_random_base(const Config& c, Grains& g, const std::function<bool()>& stop_requested = {});
inline constexpr double random_base_pack_holdup = 2.0;    //!< H̃ of the pack (D)
inline constexpr double random_base_touch = 0.05;         //!< how near the plane a grain's lowest point is (D)
inline constexpr std::uint64_t random_base_salt = 0x9E3779B97F4A7C15;

}  // namespace flatchute
