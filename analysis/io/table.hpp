#pragma once
#include <string>
#include <vector>

#include "core/config.hpp"

namespace flatchute::analysis {

//! \brief A column-oriented table with units, written as CSV behind a provenance header.
//! The one table format of every analysis and fit tool (docs/analysis.md).
struct Table {
  struct Column {
    std::string name, units;
    std::vector<double> values;
  };
  std::vector<Column> columns;

  Table& add(std::string name, std::string units, std::vector<double> values);
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().values.size(); }
  const std::vector<double>& column(const std::string& name) const;
};

//! \brief Named scalars with an error bar each (value, error, units, note).
struct Summary {
  struct Entry {
    std::string quantity;
    double value, error;
    std::string units, note;
  };
  std::vector<Entry> entries;
  void add(std::string quantity, double value, double error, std::string units, std::string note = "");
  const Entry& get(const std::string& quantity) const;
};

//! Writes atomically (temp + rename): `# ...` provenance lines, `# units:` line, header, rows.
void write_table(const std::string& path, const Table& t, const std::string& provenance);
void write_summary(const std::string& path, const Summary& s, const std::string& provenance);
//! PATH, or PATH.gz when only the gzipped copy exists.
Table read_table(const std::string& path);
Summary read_summary(const std::string& path);

//! GSL and NLopt versions, "key: value" lines (for --version).
std::string analysis_build_info();

}  // namespace flatchute::analysis
