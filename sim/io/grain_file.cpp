#include "io/grain_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "core/channel.hpp"
#include "core/initial.hpp"
#include "io/hdf5_file.hpp"
#include "io/lammps_data.hpp"
#include "io/text_number.hpp"

namespace flatchute {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

//! The longest line of a grain file: eleven columns of 17 significant digits take about 300 characters.
constexpr std::size_t longest_line = 4096;

//! The next line of a CSV grain file into `line` (false at the end), read within longest_line
//! characters of text: a binary or a huge one-line file is refused at its first line, in bounded memory.
bool next_line(std::istream& in, std::string& line, const std::string& path, int line_no) {
  line.clear();
  for (int ch = in.get(); ch != std::char_traits<char>::eof(); ch = in.get()) {
    if (ch == '\n') return true;
    if ((ch < 0x20 && ch != '\t' && ch != '\r') || ch == 0x7F)
      throw ConfigError(fmt::format("{}:{}: a control character (byte {:#04x}): a grain file is CSV text, or HDF5 "
                                    "named *.h5", path, line_no, ch));
    if (line.size() == longest_line)
      throw ConfigError(fmt::format("{}:{}: a line longer than {} characters: a grain file is CSV text with one grain "
                                    "a line, or HDF5 named *.h5", path, line_no, longest_line));
    line += static_cast<char>(ch);
  }
  return !line.empty();
}

//! The columns of a grain file's header (its first line that is neither empty nor a comment): name → index.
std::map<std::string, std::size_t> read_header(std::istream& in, const std::string& path, int& line_no) {
  std::vector<std::string> header;
  for (std::string line; header.empty() && next_line(in, line, path, line_no + 1);) {
    ++line_no;
    if (!line.empty() && line[0] != '#') header = split_csv(line);
  }
  static const std::vector<std::string> known = {"id", "diameter", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"};
  std::map<std::string, std::size_t> column;
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (std::find(known.begin(), known.end(), header[k]) == known.end())
      throw ConfigError(fmt::format("{}:{}: unknown column '{}'; allowed: id, diameter, x, y, z, vx, vy, vz, wx, wy, wz",
                                    path, line_no, header[k]));
    if (!column.emplace(header[k], k).second)
      throw ConfigError(fmt::format("{}:{}: the column '{}' is named twice", path, line_no, header[k]));
  }
  for (const char* required : {"diameter", "x", "y", "z"})
    if (!column.count(required))
      throw ConfigError(fmt::format("{}: the header must name the column '{}' (diameter, x, y, z are required)", path,
                                    required));
  return column;
}


Grains read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("cannot read grain file '{}'", path));
  int line_no = 0;
  const auto column = read_header(in, path, line_no);
  Grains g;
  const std::size_t most = most_grains();
  for (std::string line; next_line(in, line, path, line_no + 1);) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    if (g.size() == most)
      throw ConfigError(fmt::format("{}:{}: more grains than this machine's memory holds (at most {}, about 2 kB a "
                                    "grain)", path, line_no, most));
    auto cells = split_csv(line);
    if (cells.size() != column.size())
      throw ConfigError(fmt::format("{}:{}: {} values, the header has {} columns", path, line_no, cells.size(),
                                    column.size()));
    auto value = [&](const char* name, double fallback) {
      auto it = column.find(name);
      return it == column.end() ? fallback : finite_number(cells[it->second], fmt::format("{}:{}: column '{}'", path, line_no, name));
    };
    const double id = value("id", static_cast<double>(g.size()));
    if (id != std::floor(id) || std::abs(id) > 0x1p53)
      throw ConfigError(fmt::format("{}:{}: column 'id' = {} is not allowed: an id is a whole number", path, line_no,
                                    cells[column.at("id")]));
    g.add(static_cast<std::int64_t>(id), value("diameter", 0), value("x", 0), value("y", 0), value("z", 0),
          value("vx", 0), value("vy", 0), value("vz", 0), value("wx", 0), value("wy", 0), value("wz", 0));
  }
  g.mobile_count = g.size();
  return g;
}

Grains read_hdf5(const std::string& path) {
  try {
    auto f = h5::File::open(path);
    if (f.rows("/grains/id") > most_grains())
      throw ConfigError(fmt::format("{}: {} grains, more than this machine's memory holds (at most {}, about 2 kB a "
                                    "grain)", path, f.rows("/grains/id"), most_grains()));
    auto id = f.read_ints("/grains/id");
    auto d = f.read_doubles("/grains/diameter");
    auto p = f.read_doubles("/grains/position", 3);
    auto v = f.read_doubles("/grains/velocity", 3);
    auto w = f.read_doubles("/grains/angular_velocity", 3);
    const std::size_t n = id.size();
    if (d.size() != n || p.size() != 3 * n || v.size() != 3 * n || w.size() != 3 * n)
      throw ConfigError(fmt::format("{}: /grains datasets have different lengths", path));
    Grains g;
    for (std::size_t i = 0; i < n; ++i)
      g.add(id[i], d[i], p[3 * i], p[3 * i + 1], p[3 * i + 2], v[3 * i], v[3 * i + 1], v[3 * i + 2], w[3 * i],
            w[3 * i + 1], w[3 * i + 2]);
    g.mobile_count = n;
    return g;
  } catch (const h5::Error& e) {
    throw ConfigError(fmt::format("grain file: {}", e.what()));
  }
}

//! Grains binned in columns of cells at least a largest diameter wide: a touching partner is in the
//! grain's cell or a neighbouring one.
void refuse_overlaps(const Grains& g, const Config& c, const std::string& path) {
  double d_max = 0;
  for (double d : g.diameter) d_max = std::max(d_max, d);
  const int nx = std::max(1, static_cast<int>(c.length / d_max)), ny = std::max(1, static_cast<int>(c.width / d_max));
  const double cx = c.length / nx, cy = c.width / ny;
  auto cell_of = [&](std::size_t i) {
    return std::pair{std::clamp(static_cast<int>(g.x[i] / cx), 0, nx - 1), std::clamp(static_cast<int>(g.y[i] / cy), 0, ny - 1)};
  };
  std::map<std::pair<int, int>, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < g.size(); ++i) cells[cell_of(i)].push_back(i);
  auto where = [&](std::size_t i) { return fmt::format("grain {} (id {})", i, g.id[i]); };
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = 0.5 * g.diameter[i];
    const double into_base = r - g.z[i], into_side = c.side_walls ? r - std::min(g.y[i], c.width - g.y[i]) : 0;
    if (std::max(into_base, into_side) > start_overlap_tolerance)
      throw ConfigError(fmt::format("grain file '{}': {} overlaps the {} by {:.3g} D (at most {} D is allowed at the "
                                    "start)", path, where(i), into_base > into_side ? "base" : "side wall",
                                    std::max(into_base, into_side), start_overlap_tolerance));
    const auto [ci, cj] = cell_of(i);
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const int a = (ci + di + nx) % nx, b = c.side_walls ? cj + dj : (cj + dj + ny) % ny;
        const auto it = cells.find({a, b});
        if (it == cells.end()) continue;
        for (const std::size_t j : it->second) {
          if (j <= i) continue;
          const double dx = Channel::nearest(g.x[j] - g.x[i], c.length), dz = g.z[j] - g.z[i];
          const double dy = c.side_walls ? g.y[j] - g.y[i] : Channel::nearest(g.y[j] - g.y[i], c.width);
          const double overlap = 0.5 * (g.diameter[i] + g.diameter[j]) - std::sqrt(dx * dx + dy * dy + dz * dz);
          if (overlap > start_overlap_tolerance)
            throw ConfigError(fmt::format("grain file '{}': {} and {} overlap by {:.3g} D (at most {} D is allowed at "
                                          "the start: a pack at rest overlaps by ~1e-4 D, a flow by ~0.005 D)", path, where(i), where(j),
                                          overlap, start_overlap_tolerance));
        }
      }
  }
}

//! Every value finite (an HDF5 file's too; a CSV file's are checked as they are read), and none the time
//! step cannot follow: the smallest diameter present and the fastest grain (validate_step_resolves).
void refuse_unresolved(const Grains& g, const Config& c, const std::string& path) {
  double d_min = std::numeric_limits<double>::infinity(), fastest = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double values[] = {g.diameter[i], g.x[i], g.y[i], g.z[i], g.vx[i], g.vy[i], g.vz[i], g.wx[i], g.wy[i], g.wz[i]};
    for (const double v : values)
      if (!std::isfinite(v))
        throw ConfigError(fmt::format("grain file '{}', grain {} (id {}): a value is not finite ({})", path, i, g.id[i], v));
    d_min = std::min(d_min, g.diameter[i]);
    const double speed = std::hypot(g.vx[i], g.vy[i], g.vz[i]);
    const double spin = 0.5 * g.diameter[i] * std::hypot(g.wx[i], g.wy[i], g.wz[i]);
    fastest = std::max(fastest, speed + spin);
  }
  validate_step_resolves(c, d_min, fastest, fmt::format("the grains of '{}'", path));
}

}  // namespace

Grains read_grain_file(const std::string& path, const Config& c) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw ConfigError(fmt::format("initial.file '{}' {}", path, std::filesystem::exists(path, error)
                                      ? "is not a file (a directory?): it names a grain file, CSV or HDF5"
                                      : "does not exist"));
  Grains g = ends_with(path, ".h5") || ends_with(path, ".hdf5") ? read_hdf5(path)
             : ends_with(path, ".data")                     ? read_lammps_data(path, c, lammps_id_offset)
             : ends_with(path, ".dump")                     ? read_lammps_dump(path, c, lammps_id_offset)
                                                            : read_csv(path);
  if (g.size() == 0) throw ConfigError(fmt::format("grain file '{}' holds no grains", path));
  std::map<std::int64_t, std::size_t> seen;
  for (std::size_t i = 0; i < g.size(); ++i) {
    auto where = [&] { return fmt::format("grain file '{}', grain {} (id {})", path, i, g.id[i]); };
    if (!seen.emplace(g.id[i], i).second) throw ConfigError(fmt::format("{}: the id is used twice", where()));
    if (!(g.diameter[i] > 0)) throw ConfigError(fmt::format("{}: diameter {} must be > 0", where(), g.diameter[i]));
    if (g.z[i] < 0) throw ConfigError(fmt::format("{}: z = {} is below the base z = 0", where(), g.z[i]));
    if (c.side_walls && (g.y[i] < 0 || g.y[i] > c.width))
      throw ConfigError(fmt::format("{}: y = {} is outside the walls, 0 <= y <= {}", where(), g.y[i], c.width));
    // Wrap only what lies outside the cell: a snapshot read back keeps its positions bit for bit.
    auto wrap = [](double v, double period) {
      return v >= 0 && v < period ? v : std::fmod(std::fmod(v, period) + period, period);
    };
    g.x[i] = wrap(g.x[i], c.length);
    if (!c.side_walls) g.y[i] = wrap(g.y[i], c.width);
    g.x_start[i] = g.x[i];
  }
  refuse_overlaps(g, c, path);
  refuse_unresolved(g, c, path);
  return g;
}

}  // namespace flatchute
