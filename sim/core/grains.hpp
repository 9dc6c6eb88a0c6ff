#pragma once
#include <cstddef>
#include <cstdint>
#include <cmath>
#include <optional>
#include <vector>

namespace flatchute {

//! Mass of a grain of diameter d (uniform density: m(D) = 1), in m. An expression, not an array:
//! the integration pass and the contact law read the diameter anyway, and each array fewer is a
//! stream fewer for the integration pass and a gather fewer for the law.
[[gnu::always_inline]] inline double grain_mass(double d) { return d * d * d; }
//! Moment of inertia of a grain of diameter d, 2/5 m r² with r = d/2 (m D²).
[[gnu::always_inline]] inline double grain_inertia(double d) { return 0.1 * d * d * d * d * d; }

//! Reorders one per-grain array: the entry now at i is the one that was at new_to_old[i].
template <class Array>
void reorder(Array& a, const std::vector<std::uint32_t>& new_to_old) {
  const Array old = a;
  for (std::size_t i = 0; i < new_to_old.size(); ++i) a[i] = old[new_to_old[i]];
}

//! \brief All grains, one flat array per quantity (structure of arrays), in reduced units.
//!
//! Grains [0, mobile_count) move; the rest are the fixed grains of a bumpy base, which take
//! part in contacts but are never integrated. Positions are kept inside the periodic cell;
//! image_x/image_y count the wraps so that unwrapped positions (distance travelled) stay exact.
struct Grains {
  std::vector<std::int64_t> id;
  std::vector<double> diameter;                 // D; mass and inertia: grain_mass, grain_inertia
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz;
  std::vector<double> fx, fy, fz, tx, ty, tz;   // force (mg) and torque (mgD) of the last evaluation
  std::vector<std::int64_t> image_x, image_y;
  std::vector<double> x_start;                  // unwrapped x at release, for the distance travelled
  std::size_t mobile_count = 0;

  std::size_t size() const { return id.size(); }

  //! Reorders every per-grain array: the grain now at i is the one that was at new_to_old[i].
  void permute(const std::vector<std::uint32_t>& new_to_old) {
    reorder(id, new_to_old), reorder(diameter, new_to_old), reorder(image_x, new_to_old);
    reorder(image_y, new_to_old), reorder(x_start, new_to_old);
    for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz}) reorder(*a, new_to_old);
  }
  //! Appends a grain.
  void add(std::int64_t grain_id, double d, double px, double py, double pz, double pvx = 0, double pvy = 0,
           double pvz = 0, double pwx = 0, double pwy = 0, double pwz = 0) {
    id.push_back(grain_id);
    diameter.push_back(d);
    x.push_back(px), y.push_back(py), z.push_back(pz);
    vx.push_back(pvx), vy.push_back(pvy), vz.push_back(pvz);
    wx.push_back(pwx), wy.push_back(pwy), wz.push_back(pwz);
    for (auto* f : {&fx, &fy, &fz, &tx, &ty, &tz}) f->push_back(0.0);
    image_x.push_back(0), image_y.push_back(0);
    x_start.push_back(px);
  }
};

//! \brief A mobile grain whose position, velocity, force, angular velocity or torque is not a finite number.
struct NonFinite {
  std::size_t grain;     //!< its index
  const char* quantity;  //!< "position", "velocity", "force", "angular velocity" or "torque"
  double value;
};
//! The first such grain, if any.
inline std::optional<NonFinite> first_non_finite(const Grains& g) {
  for (std::size_t i = 0; i < g.mobile_count; ++i) {
    const double values[] = {g.x[i],  g.y[i],  g.z[i],  g.vx[i], g.vy[i], g.vz[i], g.fx[i], g.fy[i],
                             g.fz[i], g.wx[i], g.wy[i], g.wz[i], g.tx[i], g.ty[i], g.tz[i]};
    static constexpr const char* quantity[] = {"position", "velocity", "force", "angular velocity", "torque"};
    for (int k = 0; k < 15; ++k)
      if (!std::isfinite(values[k])) return NonFinite{i, quantity[k / 3], values[k]};
  }
  return std::nullopt;
}

}  // namespace flatchute
