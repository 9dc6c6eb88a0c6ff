#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "io/lammps_data.hpp"
#include "io/snapshot.hpp"

namespace flatchute {

//! \brief The formats a run's snapshots export to, for LAMMPS, OVITO, ParaView and ASE.
enum class TrajectoryFormat {
  lammps_dump,   //!< LAMMPS text dump: id type x y z vx vy vz omegax omegay omegaz radius diameter
  extended_xyz,  //!< extended XYZ: Lattice, Properties=species:S:1:pos:R:3:velo:R:3:omega:R:3:radius:R:1:id:I:1:type:I:1
};

//! Writes every snapshot as one frame of `path` (through a temporary file and a rename). Mobile grains
//! are type 1, the fixed grains of a bumpy base type 2 (zero velocity), with ids after the mobile
//! grains'; a dump's ids are the grains' plus `dump_id_offset`. Extended XYZ names every grain's
//! species X (no element: ASE reads it as a dummy atom) with its type in a column. The box is the
//! channel: 0 ≤ x < L periodic, 0 ≤ y ≤ W (periodic without side walls), 0 ≤ z ≤ the highest grain's top
//! over the run. Reduced units (D, sqrt(gD), sqrt(g/D)).
void export_trajectory(const std::vector<Snapshot>& frames, const Config& c, TrajectoryFormat format,
                       const std::string& path, std::int64_t dump_id_offset = lammps_id_offset);

}  // namespace flatchute
