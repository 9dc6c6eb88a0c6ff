#include "io/trajectory_export.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "io/hdf5_file.hpp"

namespace flatchute {
namespace {

//! One grain of a frame, mobile or fixed.
struct Row {
  std::int64_t id;
  int type;
  const double *x, *v, *w;
  double radius;
};

std::vector<Row> rows_of(const Snapshot& s) {
  static const double still[3] = {0, 0, 0};
  std::vector<Row> rows;
  for (std::size_t i = 0; i < s.grain_count(); ++i)
    rows.push_back({s.id[i], 1, &s.position[3 * i], &s.velocity[3 * i], &s.angular_velocity[3 * i], 0.5 * s.diameter[i]});
  // Fixed grains get ids after the mobile ones' largest, in their stored order.
  std::int64_t next = s.id.empty() ? 0 : *std::max_element(s.id.begin(), s.id.end()) + 1;
  for (std::size_t i = 0; i < s.base_grain_diameter.size(); ++i)
    rows.push_back({next++, 2, &s.base_grain_position[3 * i], still, still, 0.5 * s.base_grain_diameter[i]});
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
  return rows;
}

void write_dump_frame(std::ostream& out, const Snapshot& s, const Config& c, double top, std::int64_t id_offset) {
  const auto rows = rows_of(s);
  out << fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp {} ff\n", s.step, rows.size(),
                     c.side_walls ? "ff" : "pp");
  out << fmt::format("0 {}\n0 {}\n0 {}\n", c.length, c.width, top);
  out << "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius diameter\n";
  for (const Row& r : rows)
    out << fmt::format("{} {} {} {} {} {} {} {} {} {} {} {} {}\n", r.id + id_offset, r.type, r.x[0], r.x[1], r.x[2], r.v[0], r.v[1],
                       r.v[2], r.w[0], r.w[1], r.w[2], r.radius, 2 * r.radius);
}

void write_xyz_frame(std::ostream& out, const Snapshot& s, const Config& c, double top) {
  const auto rows = rows_of(s);
  out << rows.size() << "\n";
  out << fmt::format("Lattice=\"{} 0 0 0 {} 0 0 0 {}\" Properties=species:S:1:pos:R:3:velo:R:3:omega:R:3:radius:R:1:"
                     "id:I:1:type:I:1 Time={} Step={} pbc=\"T {} F\" units=\"reduced: D, sqrt(gD), sqrt(g/D), sqrt(D/g)\"\n",
                     c.length, c.width, top, s.time, s.step, c.side_walls ? "F" : "T");
  for (const Row& r : rows)
    out << fmt::format("X {} {} {} {} {} {} {} {} {} {} {} {}\n", r.x[0], r.x[1], r.x[2], r.v[0], r.v[1], r.v[2], r.w[0],
                       r.w[1], r.w[2], r.radius, r.id, r.type);
}

}  // namespace

void export_trajectory(const std::vector<Snapshot>& frames, const Config& c, TrajectoryFormat format,
                       const std::string& path, std::int64_t dump_id_offset) {
  double top = 1;
  for (const auto& s : frames)
    for (std::size_t i = 0; i < s.grain_count(); ++i) top = std::max(top, s.position[3 * i + 2] + 0.5 * s.diameter[i]);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    for (const auto& s : frames)
      if (format == TrajectoryFormat::lammps_dump)
        write_dump_frame(out, s, c, top, dump_id_offset);
      else
        write_xyz_frame(out, s, c, top);
    if (!out.flush()) throw h5::Error(fmt::format("cannot write '{}'", tmp));
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace flatchute
