#pragma once
#include <string>
#include <vector>

namespace flatchute {

//! One snapshot file as listed in the XDMF sidecar.
struct XdmfEntry {
  std::string file;  //!< relative to the XDMF file
  double time;       //!< sqrt(D/g)
};

//! What every snapshot of a run holds: its mobile grains and the fixed grains of a bumpy base.
struct XdmfGrains {
  std::size_t mobile, base;
};

//! The channel as ParaView draws it: the base z = 0 and, with side walls, the walls y = 0 and y = W,
//! over one period 0 ≤ x ≤ L, up to `height` (D).
struct XdmfChannel {
  double length, width, height;
  bool side_walls;
};

//! The file beside an XDMF file `path` (NAME.xdmf) that holds its vertex lists: NAME.vertices.h5.
std::string xdmf_vertices_path(const std::string& path);

//! Writes (atomically) an XDMF 3 file that ParaView opens, with its default reader (Xdmf3) or the
//! legacy one, as the snapshots in time: at each time a spatial collection of three blocks, `grains`
//! (points with their id, diameter, velocity and angular velocity, one vertex cell each), `base_grains`
//! (the fixed grains of a bumpy base, with their diameter) and `channel` (the base and walls as
//! quadrilaterals). The vertex cells' connectivity (0 … N−1) is in xdmf_vertices_path(path), written too:
//! Xdmf3 makes no cells of a Polyvertex topology without one, and reads none inline from a shared item.
void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries, const XdmfGrains& grains,
                const XdmfChannel& channel);

}  // namespace flatchute
