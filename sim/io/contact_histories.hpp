#pragma once
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/contact_history.hpp"
#include "io/hdf5_file.hpp"

namespace flatchute {

//! Writes the contact histories `records` (of a record of ContactHistory's shape: its `fields`, as
//! `values` doubles) into GROUP, one dataset per field (GROUP/NAME, its units, a row per contact),
//! in the order of `records`.
template <class History>
void write_histories(h5::File& f, const std::string& group, const std::vector<History>& records) {
  std::vector<double> values(records.size() * History::values);
  for (std::size_t q = 0; q < records.size(); ++q) records[q].write_values(&values[q * History::values]);
  int first = 0;  // the field's first value in a record's values
  for (const HistoryField& field : History::fields) {
    std::vector<double> column;
    column.reserve(records.size() * static_cast<std::size_t>(field.components));
    for (std::size_t q = 0; q < records.size(); ++q)
      for (int c = 0; c < field.components; ++c) column.push_back(values[q * History::values + first + c]);
    f.write(group + "/" + field.name, field.units, column, static_cast<std::size_t>(field.components));
    first += field.components;
  }
}

//! The `count` histories write_histories wrote into GROUP of `f` (the file at `path`, for messages).
template <class History>
std::vector<History> read_histories(h5::File& f, const std::string& group, std::size_t count, const std::string& path) {
  std::vector<double> values(count * History::values);
  int first = 0;
  for (const HistoryField& field : History::fields) {
    const std::vector<double> column = f.read_doubles(group + "/" + field.name, static_cast<std::size_t>(field.components));
    if (column.size() != count * static_cast<std::size_t>(field.components))
      throw h5::Error(fmt::format("{}: {}/{} holds {} rows, not the {} contacts beside it", path, group, field.name,
                                  column.size() / static_cast<std::size_t>(field.components), count));
    for (std::size_t q = 0; q < count; ++q)
      for (int c = 0; c < field.components; ++c) values[q * History::values + first + c] = column[q * field.components + c];
    first += field.components;
  }
  std::vector<History> records;
  records.reserve(count);
  for (std::size_t q = 0; q < count; ++q) records.push_back(History::from_values(&values[q * History::values]));
  return records;
}

}  // namespace flatchute
