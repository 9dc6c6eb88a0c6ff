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

//! Writes (atomically) an XDMF 3 temporal collection so that ParaView opens the snapshots as points
//! with diameter, velocity and angular velocity.
void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries);

}  // namespace flatchute
