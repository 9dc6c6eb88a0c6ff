#pragma once
#include <cmath>
#include <exception>
#include <string>

#include <fmt/format.h>

#include "core/config.hpp"

namespace flatchute {

//! The whole of `text` read as a finite number, or a ConfigError "`what` = 'text' is not a finite number"
//! (grain files and LAMMPS data files: a cell that is empty, NaN, ±inf or holds more than a number).
inline double finite_number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(v))
    throw ConfigError(fmt::format("{} = '{}' is not a finite number", what, text));
  return v;
}

}  // namespace flatchute
