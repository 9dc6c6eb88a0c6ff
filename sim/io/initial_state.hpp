#pragma once
#include "core/config.hpp"
#include "core/grains.hpp"

namespace flatchute {

//! The initial state the config asks for: the paper's drop (core/initial.hpp) or a grain file
//! (io/grain_file.hpp), with the bumpy base when requested.
Grains initial_grains(const Config& c);

}  // namespace flatchute
