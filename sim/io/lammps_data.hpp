#pragma once
#include <cstdint>
#include <string>

#include "core/config.hpp"
#include "core/grains.hpp"
#include "io/snapshot.hpp"

namespace flatchute {

//! LAMMPS numbers atoms from 1 (read_dump and rerun refuse an id of 0): a LAMMPS file holds a grain's id
//! plus this, unless asked otherwise.
constexpr std::int64_t lammps_id_offset = 1;

//! \brief A grain state as a LAMMPS data file (`atom_style sphere`, `units lj` in our reduced units),
//! what LAMMPS's read_data takes and write_data writes (docs/for-lammps-users.md).
//!
//! Atoms `id type diameter density x y z`, with id = ours + `id_offset` (LAMMPS numbers atoms from
//! 1), type 1 the mobile grains and type 2 a bumpy base's fixed grains (ids after the mobile ones'),
//! density 6/π (a grain of diameter D has mass 1); Velocities `id vx vy vz ωx ωy ωz`; the box is the
//! channel, 0 ≤ z ≤ the highest grain's top + 1 D. Every number in its shortest round-trip digits: read back,
//! the state is the same to the last bit.
void write_lammps_data(const Snapshot& s, const Config& c, const std::string& path, std::int64_t id_offset);

//! A LAMMPS input that runs the state of `data_file` (write_lammps_data) with the run's contacts, walls,
//! gravity, time step and skin: gran/hooke/history between grains (a bumpy base's grains, type 2,
//! frozen), wall/gran hooke/history on a flat base and the side walls, nve/sphere. LAMMPS's damping is
//! γ m_eff with γ matched at two grains of diameter D (a grain on a wall): the numbers are those of
//! flatchute's `contact.model.damping = "mean_pair"`; its tangential spring is flatchute's other readings
//! (docs/fidelity.md). The file says so.
void write_lammps_input(const Config& c, const std::string& data_file, const std::string& path);

//! The mobile grains of a LAMMPS data file (type 1), ids less `id_offset`; a bumpy base's grains (type
//! 2) are left out, the run making its own base from its config (refused when the config's base is
//! flat). Refused, naming the file and line: another atom style, a density other than 6/π, an atom
//! without its velocities, a type other than 1 or 2.
Grains read_lammps_data(const std::string& path, const Config& c, std::int64_t id_offset);

//! The mobile grains (type 1) of a LAMMPS text dump's last frame, ids less `id_offset`: its columns
//! named (`ITEM: ATOMS id type x y z ...`), id, type, x, y, z and diameter (or radius) required, vx vy vz
//! and omegax omegay omegaz read when there (else 0); type-2 atoms (a bumpy base's) left out as in
//! read_lammps_data. What `flatchute-export --format lammps-dump` and LAMMPS's `write_dump custom` write.
Grains read_lammps_dump(const std::string& path, const Config& c, std::int64_t id_offset);

}  // namespace flatchute
