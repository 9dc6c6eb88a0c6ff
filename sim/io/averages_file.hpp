#pragma once
#include <optional>
#include <string>
#include <vector>

#include "average/time_averages.hpp"
#include "io/hdf5_file.hpp"

namespace flatchute {

//! \brief One closed block of a run's time averages: (start, end] and its sums.
struct AverageBlock {
  double start = 0, end = 0;  //!< sqrt(D/g)
  WindowSums sums;
};

//! \brief averages.h5 as read back (docs/snapshot-format.md, "averages.h5").
struct AveragesFile {
  Config config;
  std::string state;            //!< waiting | averaging | complete | stopped, when written
  double window_start = 0;      //!< sqrt(D/g)
  bool started_steady = false;  //!< the window started on the steady-state test (not at a fixed or latest time)
  std::vector<AverageBlock> blocks;
};

//! Writes every closed block (through a temporary file and a rename: a crash leaves the last good file).
void write_averages(const std::string& path, const Config& c, const TimeAverages& averages,
                    const std::vector<AverageBlock>& blocks);
//! Throws h5::Error naming the file and what is missing.
AveragesFile read_averages(const std::string& path);

//! A WindowSums in group `group` of an HDF5 file (averages.h5 blocks and checkpoints' open block).
void write_window_sums(h5::File& f, const std::string& group, const WindowSums& s);
WindowSums read_window_sums(const h5::File& f, const std::string& group, const Config& c);
//! Into `empty`, whose grid the caller chose (an analysis window's, not the config's averaging grid):
//! throws h5::Error when the file's grids have another size.
WindowSums read_window_sums(const h5::File& f, const std::string& group, WindowSums empty);

//! The averaging state in a checkpoint (group /averaging), and back.
void write_averaging_state(h5::File& f, const TimeAverages& averages);
//! Empty when the checkpoint has no /averaging group.
std::optional<std::pair<TimeAverages::Saved, WindowSums>> read_averaging_state(const h5::File& f, const Config& c);

}  // namespace flatchute
