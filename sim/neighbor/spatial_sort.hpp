#pragma once
#include <cstdint>
#include <vector>

#include "core/channel.hpp"
#include "core/grains.hpp"

namespace flatchute {

//! \brief A spatial order of the grains: mobile grains by cell of a grid of spacing `cell` (rows in x,
//! then z, then y, so that bands in y are runs of consecutive grains), ties by their current index; the fixed grains of a bumpy base stay at the end.
//! Neighbours then sit close in memory. Returns new_to_old (see Grains::permute).
//!
//! The engine reorders at fixed steps (integration.sort_every), never at list rebuilds, so that the
//! order — and with it every force sum — is a function of the trajectory alone.
std::vector<std::uint32_t> spatial_order(const Grains& g, const Channel& box, double cell);

}  // namespace flatchute
