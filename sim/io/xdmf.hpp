#pragma once
#include <string>
#include <vector>

namespace flatchute {

//! One snapshot file as listed in the XDMF sidecar.
struct XdmfEntry {
  std::string file;  //!< relative to the XDMF file
  double time;
  std::size_t grains;
};

//! The channel as ParaView draws it: the base z = 0 and, with side walls, the walls y = 0 and y = W,
//! over one period 0 ≤ x ≤ L, up to `height` (D).
struct XdmfChannel {
  double length, width, height;
  bool side_walls;
};

//! Writes (atomically) an XDMF 3 file that ParaView opens as the snapshots in time (points with their
//! id, diameter, velocity and angular velocity) beside the channel's base and walls (quadrilaterals).
void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries, const XdmfChannel& channel);

}  // namespace flatchute
