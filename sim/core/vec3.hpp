#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace flatchute {
//! \brief A 3-vector in the channel frame: x down the slope, y across, z normal to the base.
using Vec3 = Eigen::Vector3d;
}  // namespace flatchute
