#include "io/lammps_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "contact/pair_law.hpp"
#include "core/initial.hpp"
#include "io/hdf5_file.hpp"
#include "io/text_number.hpp"

namespace flatchute {
namespace {

//! A grain of diameter D has mass 1 (m = density · π d³ / 6).
constexpr double density = 6 / std::numbers::pi;

}  // namespace

void write_lammps_data(const Snapshot& s, const Config& c, const std::string& path, std::int64_t id_offset) {
  const std::size_t mobile = s.grain_count(), fixed = s.base_grain_diameter.size();
  double top = 1;
  for (std::size_t i = 0; i < mobile; ++i) top = std::max(top, s.position[3 * i + 2] + 0.5 * s.diameter[i]);
  std::int64_t next = id_offset;
  for (const auto id : s.id) next = std::max(next, id + id_offset + 1);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << fmt::format("flatchute state at t = {} sqrt(D/g) (step {}), reduced units D, m, g (LAMMPS units lj)\n\n"
                       "{} atoms\n{} atom types\n\n0 {} xlo xhi\n0 {} ylo yhi\n0 {} zlo zhi\n\n"
                       "Atoms # sphere\n\n", s.time, s.step, mobile + fixed, fixed ? 2 : 1, c.length, c.width, top + 1);
    for (std::size_t i = 0; i < mobile; ++i)
      out << fmt::format("{} 1 {} {} {} {} {}\n", s.id[i] + id_offset, s.diameter[i], density,
                         s.position[3 * i], s.position[3 * i + 1], s.position[3 * i + 2]);
    for (std::size_t k = 0; k < fixed; ++k)
      out << fmt::format("{} 2 {} {} {} {} {}\n", next + static_cast<std::int64_t>(k),
                         s.base_grain_diameter[k], density, s.base_grain_position[3 * k],
                         s.base_grain_position[3 * k + 1], s.base_grain_position[3 * k + 2]);
    out << "\nVelocities\n\n";
    for (std::size_t i = 0; i < mobile; ++i)
      out << fmt::format("{} {} {} {} {} {} {}\n", s.id[i] + id_offset, s.velocity[3 * i],
                         s.velocity[3 * i + 1], s.velocity[3 * i + 2], s.angular_velocity[3 * i],
                         s.angular_velocity[3 * i + 1], s.angular_velocity[3 * i + 2]);
    for (std::size_t k = 0; k < fixed; ++k) out << fmt::format("{} 0 0 0 0 0 0\n", next + static_cast<std::int64_t>(k));
    if (!out.flush()) throw h5::Error(fmt::format("cannot write '{}'", tmp));
  }
  std::filesystem::rename(tmp, path);
}

namespace {

//! LAMMPS's `kn kt gamma_n gamma_t mu 1` of one pair type: its damping is γ m_eff, matched to ours at the
//! reference pair (m_eff = reference_mass), where γ = factor · sqrt(m_eff) / m_eff.
std::string hooke_history(const ContactInputs& in, double reference_mass) {
  const PairLaw law = derive_pair_law(in, {}, reference_mass);
  const double root = std::sqrt(reference_mass);
  return fmt::format("{} {} {} {} {} 1", law.k_n, law.k_t, law.gamma_n_factor / root,
                     law.gamma_t_factor / root, law.mu);
}

}  // namespace

void write_lammps_input(const Config& c, const std::string& data_file, const std::string& path) {
  const double theta = c.angle_deg * std::numbers::pi / 180;
  const std::string grains = is_bumpy(c.base) ? "grains" : "all";
  std::string text = fmt::format(
      "# The state of {} under the paper's model with this run's contacts, for LAMMPS (units lj: flatchute's\n"
      "# reduced units D = m = g = 1), written by flatchute-export (docs/for-lammps-users.md). LAMMPS's\n"
      "# damping is gamma * m_eff, matched to flatchute's at two grains of diameter D and at a grain of diameter D\n"
      "# on a wall: flatchute's contact.model.damping = \"mean_pair\"; its tangential spring follows flatchute's\n"
      "# LAMMPS readings of contact.model (docs/fidelity.md).\n"
      "units lj\natom_style sphere\nboundary p {} f\nnewton off\ncomm_modify vel yes\nread_data {}\n",
      data_file, c.side_walls ? "f" : "p", data_file);
  if (is_bumpy(c.base)) text += "group grains type 1\ngroup base type 2\n";
  text += fmt::format("pair_style gran/hooke/history {}\npair_coeff * *\n", hooke_history(c.grain_grain, 0.5));
  text += fmt::format("fix integrate {} nve/sphere\nfix gravity {} gravity {} vector {} 0 {}\n", grains,
                      grains, c.gravity, std::sin(theta), -std::cos(theta));
  const std::string wall = hooke_history(c.grain_wall, 1.0);
  if (!is_bumpy(c.base)) text += fmt::format("fix base {} wall/gran hooke/history {} zplane 0.0 NULL\n", grains, wall);
  if (c.side_walls)
    text += fmt::format("fix side_walls {} wall/gran hooke/history {} yplane 0.0 {}\n", grains, wall, c.width);
  text += fmt::format("timestep {}\nneighbor {} bin\nneigh_modify delay 0 every 1 check yes\n", c.dt, c.skin);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw h5::Error(fmt::format("cannot write '{}'", tmp));
  }
  std::filesystem::rename(tmp, path);
}

namespace {

//! The numbers of one line of a section, or a ConfigError naming the file and line.
std::vector<double> numbers(const std::string& line, std::size_t at_least, const std::string& where) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<double> v;
  for (std::string word; in >> word;) v.push_back(finite_number(word, where));
  if (v.size() < at_least)
    throw ConfigError(fmt::format("{}: {} values, at least {} expected", where, v.size(), at_least));
  return v;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

}  // namespace

Grains read_lammps_data(const std::string& path, const Config& c, std::int64_t id_offset) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("cannot read LAMMPS data file '{}'", path));
  struct Atom {
    double d, x, y, z;
    std::vector<double> v;
  };
  std::map<std::int64_t, Atom> atoms;  // mobile, by LAMMPS id
  std::string section, line;
  int line_no = 0, base_atoms = 0;
  std::getline(in, line), ++line_no;  // the title
  while (std::getline(in, line)) {
    const std::string where = fmt::format("{}:{}", path, ++line_no), text = trimmed(line);
    if (text.empty()) continue;
    if (std::isalpha(static_cast<unsigned char>(text[0]))) {
      section = trimmed(text.substr(0, text.find('#')));
      if (section == "Atoms" && text.find("sphere") == std::string::npos && text.find('#') != std::string::npos)
        throw ConfigError(fmt::format("{}: {}: the atoms must be atom_style sphere (id type diameter density x y z)",
                                      where, text));
      continue;
    }
    if (section == "Atoms") {
      const auto a = numbers(text, 7, where);
      if (a[1] == 2) {
        ++base_atoms;
        continue;
      }
      if (a[1] != 1) throw ConfigError(fmt::format("{}: atom type {}: 1 (a grain) or 2 (a bumpy base's) expected", where, a[1]));
      if (std::abs(a[3] / density - 1) > 1e-12)
        throw ConfigError(fmt::format("{}: density {} is not 6/π = {}, the density of a grain of mass d³ in our "
                                      "reduced units", where, a[3], density));
      atoms[static_cast<std::int64_t>(a[0])] = {a[2], a[4], a[5], a[6], {}};
    } else if (section == "Velocities") {
      const auto v = numbers(text, 7, where);
      const auto it = atoms.find(static_cast<std::int64_t>(v[0]));
      if (it != atoms.end()) it->second.v.assign(v.begin() + 1, v.begin() + 7);
    }
  }
  if (base_atoms > 0 && !is_bumpy(c.base))
    throw ConfigError(fmt::format("'{}' holds {} fixed base grains (type 2), and geometry.base = flat: use a bumpy "
                                  "base (the run makes its own from the config)", path, base_atoms));
  Grains g;
  for (const auto& [id, a] : atoms) {
    if (a.v.size() != 6) throw ConfigError(fmt::format("'{}': atom {} has no line in Velocities", path, id));
    g.add(id - id_offset, a.d, a.x, a.y, a.z, a.v[0], a.v[1], a.v[2], a.v[3], a.v[4], a.v[5]);
  }
  g.mobile_count = g.size();
  return g;
}

Grains read_lammps_dump(const std::string& path, const Config& c, std::int64_t id_offset) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("cannot read LAMMPS dump '{}'", path));
  // The last frame: each "ITEM: ATOMS" header starts a frame afresh.
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> atoms;
  int line_no = 0, base_atoms = 0;
  bool in_atoms = false;
  for (std::string line; std::getline(in, line);) {
    const std::string where = fmt::format("{}:{}", path, ++line_no);
    if (line.rfind("ITEM:", 0) == 0) {
      in_atoms = line.rfind("ITEM: ATOMS", 0) == 0;
      if (in_atoms) {
        column.clear(), atoms.clear(), base_atoms = 0;
        std::istringstream names(line.substr(11));
        std::size_t k = 0;
        for (std::string name; names >> name;) column[name] = k++;
        for (const char* required : {"id", "type", "x", "y", "z"})
          if (!column.count(required))
            throw ConfigError(fmt::format("{}: the atoms have no column '{}' (id, type, x, y, z and diameter or radius "
                                          "are required)", where, required));
        if (!column.count("diameter") && !column.count("radius"))
          throw ConfigError(fmt::format("{}: the atoms have neither a diameter nor a radius column", where));
      }
      continue;
    }
    if (!in_atoms || trimmed(line).empty()) continue;
    auto a = numbers(line, column.size(), where);
    if (a[column.at("type")] == 2) {
      ++base_atoms;
      continue;
    }
    if (a[column.at("type")] != 1)
      throw ConfigError(fmt::format("{}: atom type {}: 1 (a grain) or 2 (a bumpy base's) expected", where, a[column.at("type")]));
    atoms.push_back(std::move(a));
  }
  if (atoms.empty()) throw ConfigError(fmt::format("'{}' holds no frame of atoms of type 1", path));
  if (base_atoms > 0 && !is_bumpy(c.base))
    throw ConfigError(fmt::format("'{}' holds {} fixed base grains (type 2), and geometry.base = flat: use a bumpy "
                                  "base (the run makes its own from the config)", path, base_atoms));
  auto value = [&](const std::vector<double>& a, const char* name) {
    const auto it = column.find(name);
    return it == column.end() ? 0.0 : a[it->second];
  };
  std::sort(atoms.begin(), atoms.end(), [&](const auto& a, const auto& b) { return value(a, "id") < value(b, "id"); });
  Grains g;
  for (const auto& a : atoms)
    g.add(static_cast<std::int64_t>(value(a, "id")) - id_offset,
          column.count("diameter") ? value(a, "diameter") : 2 * value(a, "radius"), value(a, "x"), value(a, "y"),
          value(a, "z"), value(a, "vx"), value(a, "vy"), value(a, "vz"), value(a, "omegax"), value(a, "omegay"),
          value(a, "omegaz"));
  g.mobile_count = g.size();
  return g;
}

}  // namespace flatchute
