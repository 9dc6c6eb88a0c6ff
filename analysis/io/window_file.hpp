#pragma once
#include <string>
#include <vector>

#include "average/window_sums.hpp"
#include "core/config.hpp"

namespace flatchute::analysis {

//! \brief window.h5: the sums of an analysis window made from snapshots (a stopped run's pile), written
//! beside the tables, so that a run whose snapshots are not kept (a committed one) can be analysed again
//! to the same tables (docs/snapshot-format.md, "window.h5").
struct WindowFile {
  double start = 0, end = 0;       //!< the window (sqrt(D/g))
  std::size_t snapshots = 0;       //!< how many snapshots its sums hold
  std::string description;         //!< where the sums come from, as the tables' provenance says
  std::vector<std::string> warnings;  //!< what the window lacked
  std::string options;             //!< the analysis options that decide the sums (window_file_options)
  std::vector<WindowSums> blocks;  //!< the window's blocks (the error bars)
};

//! The options the sums depend on, as one text: an analysis asked with others cannot use the file.
std::string window_file_options(double window, double from, bool with_last, int blocks, double cell, double height,
                                double z_basal);
//! Through a temporary file and a rename.
void write_window_file(const std::string& path, const Config& c, const WindowFile& w);
//! For an analysis asked with `options` (window_file_options), whose grid is `empty`'s: throws, naming
//! both, when the file's sums are of an analysis asked with others.
WindowFile read_window_file(const std::string& path, const std::string& options, const WindowSums& empty);

}  // namespace flatchute::analysis
