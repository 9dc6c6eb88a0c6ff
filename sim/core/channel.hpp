#pragma once
#include <cmath>

#include "core/config.hpp"
#include "core/vec3.hpp"

namespace flatchute {

//! \brief The simulation cell: periodic along x (period L), bounded by side walls at y = 0 and
//! y = W or periodic along y, flat base at z = 0, open on top.
struct Channel {
  double length;
  double width;
  bool periodic_y;

  static Channel from(const Config& c) { return {c.length, c.width, !c.side_walls}; }

  //! Minimum-image separation; valid because positions are kept inside the cell, so |d| < period.
  static double nearest(double d, double period) {
    if (d > 0.5 * period) return d - period;
    if (d < -0.5 * period) return d + period;
    return d;
  }
  double dx(double d) const { return nearest(d, length); }
  double dy(double d) const { return periodic_y ? nearest(d, width) : d; }
};

//! Gravity in the channel frame: g = |g| (sin θ, 0, −cos θ), x down the slope.
inline Vec3 gravity_vector(const Config& c) {
  const double theta = c.angle_deg * 3.14159265358979323846 / 180.0;
  return c.gravity * Vec3(std::sin(theta), 0.0, -std::cos(theta));
}

}  // namespace flatchute
