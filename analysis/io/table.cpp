#include "io/table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <gsl/gsl_version.h>
#include <nlopt.h>
#include <zlib.h>

namespace flatchute::analysis {
namespace {

void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw std::runtime_error(fmt::format("cannot write '{}'", tmp));
  }
  std::filesystem::rename(tmp, path);
}

std::string number(double x) { return std::isfinite(x) ? fmt::format("{:.10g}", x) : "nan"; }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) out.push_back(cell), cell.clear();
    else cell += ch;
  }
  out.push_back(cell);
  return out;
}

//! The whole text of PATH, or of PATH.gz when only that exists (a committed table over 2 MiB is
//! committed gzipped: pipeline/campaign/commit.py).
std::string read_text(const std::string& path) {
  if (!std::filesystem::exists(path) && std::filesystem::exists(path + ".gz")) {
    gzFile in = gzopen((path + ".gz").c_str(), "rb");
    if (!in) throw std::runtime_error(fmt::format("cannot read table '{}.gz'", path));
    std::string text;
    char buffer[1 << 16];
    int got;
    while ((got = gzread(in, buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<std::size_t>(got));
    const bool failed = got < 0;
    gzclose(in);
    if (failed) throw std::runtime_error(fmt::format("'{}.gz' is not a readable gzip file", path));
    return text;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read table '{}'", path));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::vector<std::string>> read_rows(const std::string& path, std::vector<std::string>& header) {
  std::istringstream in(read_text(path));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) header = split(line);
    else rows.push_back(split(line));
  }
  if (header.empty()) throw std::runtime_error(fmt::format("table '{}' has no header", path));
  return rows;
}

double parse_number(const std::string& s, const std::string& path) {
  if (s == "nan") return std::nan("");
  std::size_t used = 0;
  double v = std::stod(s, &used);
  if (used != s.size()) throw std::runtime_error(fmt::format("{}: '{}' is not a number", path, s));
  return v;
}

}  // namespace

Table& Table::add(std::string name, std::string units, std::vector<double> values) {
  if (!columns.empty() && values.size() != rows())
    throw std::logic_error(fmt::format("column '{}' has {} rows, the table {}", name, values.size(), rows()));
  columns.push_back({std::move(name), std::move(units), std::move(values)});
  return *this;
}

const std::vector<double>& Table::column(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return c.values;
  throw std::runtime_error(fmt::format("table has no column '{}'", name));
}

void Summary::add(std::string quantity, double value, double error, std::string units, std::string note) {
  entries.push_back({std::move(quantity), value, error, std::move(units), std::move(note)});
}

const Summary::Entry& Summary::get(const std::string& quantity) const {
  for (const auto& e : entries)
    if (e.quantity == quantity) return e;
  throw std::runtime_error(fmt::format("summary has no quantity '{}'", quantity));
}

// The header first, then the provenance comments: numpy.genfromtxt(names=True) takes the first line
// for the names, pandas.read_csv(comment="#") skips comment lines wherever they are.
void write_table(const std::string& path, const Table& t, const std::string& provenance) {
  std::string out;
  for (std::size_t k = 0; k < t.columns.size(); ++k) {
    if (k) out += ',';
    out += t.columns[k].name;
  }
  out += "\n" + provenance + "# units:";
  for (const auto& c : t.columns) out += " " + c.name + " [" + (c.units.empty() ? "1" : c.units) + "];";
  out += "\n";
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (std::size_t k = 0; k < t.columns.size(); ++k) {
      if (k) out += ',';
      out += number(t.columns[k].values[r]);
    }
    out += "\n";
  }
  write_atomically(path, out);
}

void write_summary(const std::string& path, const Summary& s, const std::string& provenance) {
  std::string out = "quantity,value,error,units,note\n" + provenance;
  // Notes without commas (they become ';'): numpy.genfromtxt, which knows no quotes, reads the file too.
  for (const auto& e : s.entries) {
    std::string note = e.note;
    std::replace(note.begin(), note.end(), ',', ';');
    out += fmt::format("{},{},{},{},\"{}\"\n", e.quantity, number(e.value), number(e.error), e.units, note);
  }
  write_atomically(path, out);
}

Table read_table(const std::string& path) {
  std::vector<std::string> header;
  auto rows = read_rows(path, header);
  Table t;
  for (std::size_t k = 0; k < header.size(); ++k) {
    std::vector<double> v;
    for (const auto& r : rows) {
      if (r.size() != header.size()) throw std::runtime_error(fmt::format("{}: a row has {} cells, the header {}", path, r.size(), header.size()));
      v.push_back(parse_number(r[k], path));
    }
    t.add(header[k], "", std::move(v));
  }
  return t;
}

std::string analysis_build_info() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  return fmt::format("gsl: {}\nnlopt: {}.{}.{}\n", gsl_version, major, minor, bugfix);
}

Summary read_summary(const std::string& path) {
  std::vector<std::string> header;
  auto rows = read_rows(path, header);
  Summary s;
  for (const auto& r : rows) {
    if (r.size() != 5) throw std::runtime_error(fmt::format("{}: a summary row needs 5 cells", path));
    s.add(r[0], parse_number(r[1], path), parse_number(r[2], path), r[3], r[4]);
  }
  return s;
}

}  // namespace flatchute::analysis
