#include "io/run_data.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "io/hdf5_file.hpp"

namespace fs = std::filesystem;

namespace flatchute::analysis {

Series read_series(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot read the time series '{}'", path));
  Series s;
  bool header = false;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line.rfind("step,time,kinetic_energy,mean_vx,mean_distance_x,pair_contacts,wall_contacts", 0) != 0)
        throw std::runtime_error(fmt::format("{}:{}: not a flatchute series header", path, line_no));
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() != 7) throw std::runtime_error(fmt::format("{}:{}: expected 7 columns (truncated?)", path, line_no));
    s.time.push_back(v[1]), s.kinetic_energy.push_back(v[2]), s.mean_vx.push_back(v[3]), s.distance.push_back(v[4]);
    s.pair_contacts.push_back(v[5]), s.wall_contacts.push_back(v[6]);
  }
  if (!header) throw std::runtime_error(fmt::format("'{}' has no header row", path));
  return s;
}

RunData open_run(const std::string& dir) {
  RunData r;
  r.dir = dir;
  const fs::path d(dir);
  if (!fs::is_directory(d))
    throw std::runtime_error(fs::exists(d) ? fmt::format("'{}' is a file, not a run directory: give the directory "
                                                         "flatchute-sim --out wrote (config.toml, series.csv, "
                                                         "snapshots/)", dir)
                                           : fmt::format("run directory '{}' does not exist", dir));
  if (!fs::exists(d / "config.toml"))
    throw std::runtime_error(fmt::format("'{}' has no config.toml: not a flatchute run directory", dir));
  r.config = load_config((d / "config.toml").string(), {});
  r.series = read_series((d / "series.csv").string());
  const std::regex name(R"(snap_(\d{6})\.h5)");
  std::vector<std::pair<long, std::string>> found;
  if (fs::is_directory(d / "snapshots"))
    for (const auto& e : fs::directory_iterator(d / "snapshots")) {
      std::smatch m;
      const std::string file = e.path().filename().string();
      if (std::regex_match(file, m, name)) found.emplace_back(std::stol(m[1]), e.path().string());
    }
  if (found.empty() && !fs::exists(d / "averages.h5"))
    throw std::runtime_error(fmt::format("'{}/snapshots' holds no snapshot, and the run has no averages.h5", dir));
  std::sort(found.begin(), found.end());
  for (const auto& [index, path] : found) {
    r.snapshots.push_back(path);
    r.snapshot_times.push_back(static_cast<double>(index) * r.config.snapshot_every);
  }
  // A flow that stopped between two snapshots left its pile (docs/snapshot-format.md), the run's last state.
  if (fs::exists(d / "pile.h5")) {
    r.snapshots.push_back((d / "pile.h5").string());
    r.snapshot_times.push_back(h5::File::open(r.snapshots.back()).attribute_double("/", "time"));
  }
  return r;
}

}  // namespace flatchute::analysis
