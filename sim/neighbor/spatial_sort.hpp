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
//! The engine reorders at the first list build after each multiple of integration.sort_every steps
//! (Simulation::reordering_due), so that the order — and with it every force sum — is a function of
//! the trajectory and of the last reordering's step, which checkpoints keep.
std::vector<std::uint32_t> spatial_order(const Grains& g, const Channel& box, double cell);

}  // namespace flatchute
