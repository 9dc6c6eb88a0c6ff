#pragma once
#include <algorithm>
#include <cstdint>

#include "core/config.hpp"
#include "core/grains.hpp"

namespace flatchute {

//! The most grains this machine's memory (or the process's address-space limit, ulimit -v) holds,
//! at about 2 kB a grain at a run's peak (1.8 kB measured on the paper's channel).
std::size_t most_grains();

//! The number of grains whose diameters, drawn in id order, add up closest to the volume H̃ L W; a
//! ConfigError, before any is drawn, when that is no grain or more than most_grains().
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

//! \brief A bumpy base: fixed grains with their centres on the plane z = 0 on a triangular lattice,
//! jittered by 5 % of the spacing, rows along x (docs/model.md): `bumpy`, equal D grains touching (the
//! smoothest bumpy base there is); `bumpy_sparse`, D grains 1.5 D apart (gaps a grain nests in);
//! `bumpy_small`, D/2 grains touching (a finer roughness). Ids follow the mobile grains'.
struct BumpyLattice {
  double diameter, spacing;  //!< D
};
BumpyLattice bumpy_lattice(BaseKind base);

//! The top of a bumpy base's grains (z), where the drop's lowest layer is measured from; 0 when flat.
//! A random base's grains have the run's diameters: its top is the largest one's.
inline double base_surface(const Config& c) {
  if (c.base == BaseKind::bumpy_random) return 0.5 * (1 + c.polydispersity);
  return is_bumpy(c.base) ? 0.5 * bumpy_lattice(c.base).diameter : 0.0;
}

//! The lattice bases (bumpy, bumpy_sparse, bumpy_small); the random one is made by settling a pack
//! (io/initial_state.hpp, add_random_base).
void add_bumpy_base(const Config& c, Grains& g);

//! The first id no grain of `g` has: a base's grains are numbered from there.
inline std::int64_t next_free_id(const Grains& g) {
  std::int64_t next = 0;
  for (auto id : g.id) next = std::max(next, id + 1);
  return next;
}

}  // namespace flatchute
