// flatchute-export: a run's snapshots as one trajectory file that OVITO (or ASE, ParaView) opens.
#include <filesystem>
#include <regex>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "io/command_line.hpp"
#include "io/hdf5_file.hpp"
#include "io/lammps_data.hpp"
#include "io/provenance.hpp"
#include "io/trajectory_export.hpp"

int main(int argc, char** argv) {
  using namespace flatchute;
  namespace fs = std::filesystem;
  CLI::App app{
      "flatchute-export: writes the snapshots of a run directory as one trajectory: a LAMMPS text dump\n"
      "(LAMMPS's read_dump and rerun and OVITO read it: ids from 1, types 1 mobile and 2 a bumpy base's fixed\n"
      "grains, positions, velocities, angular velocities, radii, the channel's box) or extended XYZ (ASE,\n"
      "OVITO: species X, the type and id in columns), or the last snapshot as a LAMMPS data file (read_data;\n"
      "flatchute-sim starts from one named *.data) with NAME.in beside it, the LAMMPS input that runs it\n"
      "under the run's contacts, walls and gravity. Reduced units: D, sqrt(gD), sqrt(g/D).\n"
      "Exit status: 0 written, 1 a run directory or snapshot that cannot be read, 2 a bad command line.\n"
      "Example: flatchute-export runs/a21 --format lammps-dump --every 5"};
  std::string run_dir, format = "lammps-dump", out;
  int every = 1;
  std::int64_t id_offset = lammps_id_offset;
  app.add_option("run_dir", run_dir, "run directory written by flatchute-sim")->required();
  app.add_option("--format", format, "lammps-dump, xyz, or lammps-data (the last exported snapshot, for read_data)")
      ->check(CLI::IsMember({"lammps-dump", "xyz", "lammps-data"}));
  app.add_option("--out", out, "output file (default RUN_DIR/trajectory.dump or RUN_DIR/trajectory.xyz)");
  app.add_option("--every", every, "export every n-th snapshot")->check(CLI::PositiveNumber);
  app.add_option("--id-offset", id_offset, "added to each grain's id in a dump or data file (LAMMPS numbers atoms from 1)")
      ->check(CLI::NonNegativeNumber);
  app.set_version_flag("--version", build_info(), "print the code version, build flags, compiler and library versions");
  if (const auto status = flatchute::parse_command_line(app, argc, argv)) return *status;
  try {
    const fs::path snapshots = fs::path(run_dir) / "snapshots";
    if (!fs::is_directory(snapshots)) throw h5::Error(fmt::format("'{}' holds no snapshots/ folder", run_dir));
    std::vector<std::string> paths;
    const std::regex name(R"(snap_(\d{6})\.h5)");
    for (const auto& e : fs::directory_iterator(snapshots))
      if (std::regex_match(e.path().filename().string(), name)) paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
    if (paths.empty()) throw h5::Error(fmt::format("'{}' holds no snapshot", snapshots.string()));
    std::vector<Snapshot> frames;
    for (std::size_t k = 0; k < paths.size(); k += static_cast<std::size_t>(every)) frames.push_back(read_snapshot(paths[k]));
    const Config c = parse_config(frames.front().config_toml, {}, paths.front());
    if (format == "lammps-data") {
      if (out.empty()) out = (fs::path(run_dir) / "state.data").string();
      write_lammps_data(frames.back(), c, out, id_offset);
      const std::string input = (fs::path(out).parent_path() / (fs::path(out).stem().string() + ".in")).string();
      write_lammps_input(c, fs::path(out).filename().string(), input);
      fmt::print("{}: the state at t = {} of {} grains; {}: the LAMMPS input that runs it\n", out, frames.back().time,
                 frames.back().grain_count(), input);
      return 0;
    }
    const bool dump = format == "lammps-dump";
    if (out.empty()) out = (fs::path(run_dir) / (dump ? "trajectory.dump" : "trajectory.xyz")).string();
    export_trajectory(frames, c, dump ? TrajectoryFormat::lammps_dump : TrajectoryFormat::extended_xyz, out, id_offset);
    fmt::print("{}: {} frames of {} grains\n", out, frames.size(), frames.front().grain_count());
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
