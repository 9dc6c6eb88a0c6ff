#pragma once
#include "core/config.hpp"
#include "core/grains.hpp"

namespace flatchute {

//! The number of grains whose diameters, drawn in id order, add up closest to the volume H̃ L W.
std::size_t grain_count_for_holdup(const Config& c);

//! \brief Paper, "Influence of the parameters and of the initial conditions": a loose assembly of
//! agitated grains dropped at z = 2D with a low velocity and some jitter.
//!
//! Diameters uniform in [D(1-p), D(1+p)]; grains on a loose cubic lattice (spacing large enough that
//! no two jittered grains touch) filled layer by layer from initial.drop_height; positions jittered
//! and velocity components drawn uniformly in ±initial.drop_velocity, around a plug flow of
//! initial.stream_velocity along x (0 by default, the paper's release). All draws are addressed by
//! (seed, purpose, grain id).
Grains drop_assembly(const Config& c);

//! \brief The bumpy base: fixed grains of diameter D, centres on the plane z = 0, on a triangular
//! lattice of spacing D with a seeded jitter of 0.05 D in x and y; appended after the mobile grains.
void add_bumpy_base(const Config& c, Grains& g);

}  // namespace flatchute
