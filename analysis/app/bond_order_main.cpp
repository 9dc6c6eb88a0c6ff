// flatchute-bond-order: snapshots → the fraction of crystal-like grains (Steinhardt l = 6 local order).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "core/config.hpp"
#include "io/command_line.hpp"
#include "io/provenance.hpp"
#include "io/snapshot.hpp"
#include "io/table.hpp"
#include "structure/bond_order.hpp"

namespace {

using namespace flatchute;
using namespace flatchute::analysis;

//! One snapshot's row: its time, its grains' mean order, and the crystal-like fraction of all mobile grains
//! and of those away from the base, the side walls and the free surface (docs/analysis.md, "Local order").
struct OrderRow {
  double time, grains, neighbours, q6, crystal, interior, interior_crystal;
};

OrderRow order_of(const Snapshot& s, const Config& c, const BondOrderCriteria& criteria, double margin) {
  std::vector<double> position = s.position, diameter = s.diameter;
  position.insert(position.end(), s.base_grain_position.begin(), s.base_grain_position.end());
  diameter.insert(diameter.end(), s.base_grain_diameter.begin(), s.base_grain_diameter.end());
  const BondOrder b = bond_order(position, diameter, Channel::from(c), criteria);
  const std::size_t n = s.grain_count();
  if (n == 0) throw std::runtime_error("the snapshot holds no grains");
  // The free surface: the height below which 99 % of the grain centres lie (a saltating grain does not move it).
  std::vector<double> z(n);
  for (std::size_t i = 0; i < n; ++i) z[i] = s.position[3 * i + 2];
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(0.99 * (n - 1)), z.end());
  const double top = z[static_cast<std::size_t>(0.99 * (n - 1))];
  OrderRow r{s.time, static_cast<double>(n), 0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const double y = s.position[3 * i + 1], h = s.position[3 * i + 2];
    const bool inside = h >= margin && h <= top - margin && (!c.side_walls || (y >= margin && y <= c.width - margin));
    r.neighbours += b.neighbours[i], r.q6 += b.q6[i], r.crystal += b.crystal_like[i];
    r.interior += inside, r.interior_crystal += inside && b.crystal_like[i];
  }
  r.neighbours /= n, r.q6 /= n, r.crystal /= n;
  r.interior_crystal = r.interior > 0 ? r.interior_crystal / r.interior : 0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "flatchute-bond-order: the local order of the grains of snapshots (Steinhardt's q6 and the ten Wolde-Frenkel\n"
      "criterion: a bond is solid-like when the q6 coherence of its two grains exceeds --coherence, a grain\n"
      "crystal-like with at least --solid-bonds of them). One row a snapshot: time (sqrt(D/g)), grains, mean\n"
      "neighbours, mean q6, the crystal-like fraction of all mobile grains and of the interior ones (centres at\n"
      "least --margin from the base, the side walls and the free surface). docs/analysis.md, \"Local order\".\n"
      "Exit status: 0 written, 1 a snapshot that cannot be read (a message says why), 2 a bad command line."};
  std::vector<std::string> snapshots;
  std::string out;
  BondOrderCriteria criteria;
  double margin = 1.5;
  app.add_option("snapshots", snapshots, "snapshot files (.h5) of one run, in time order (required)")->required();
  app.add_option("--out", out, "CSV table to write (required)")->required();
  app.add_option("--cutoff", criteria.cutoff, "neighbours: closer than CUTOFF × (r_i + r_j) (default 1.25)")
      ->check(CLI::Range(1.0, 2.0));
  app.add_option("--coherence", criteria.coherence, "solid-like bond: q6 coherence above this (default 0.7)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--solid-bonds", criteria.solid_bonds, "crystal-like grain: at least this many solid-like bonds (default 7)")
      ->check(CLI::Range(1, 12));
  app.add_option("--margin", margin, "interior: centres at least this far from the base, side walls and surface, D (default 1.5)")
      ->check(CLI::NonNegativeNumber);
  app.set_version_flag("--version", build_info() + analysis_build_info(),
                       "print the code version, build flags, compiler and library versions");
  if (const auto status = parse_command_line(app, argc, argv)) return *status;
  try {
    Table t;
    std::vector<OrderRow> rows;
    Config first;
    for (std::size_t k = 0; k < snapshots.size(); ++k) {
      const Snapshot s = read_snapshot(snapshots[k]);
      const Config c = parse_config(s.config_toml, {}, snapshots[k]);
      if (k == 0) first = c;
      rows.push_back(order_of(s, c, criteria, margin));
      const OrderRow& r = rows.back();
      fmt::print("{}: t = {:.1f}, {} grains, {:.2f} neighbours, q6 {:.3f}, crystal-like {:.3f} (interior {:.3f} of {})\n",
                 snapshots[k], r.time, r.grains, r.neighbours, r.q6, r.crystal, r.interior_crystal, r.interior);
    }
    auto column = [&](double OrderRow::*field) {
      std::vector<double> v;
      for (const auto& r : rows) v.push_back(r.*field);
      return v;
    };
    t.add("time", "sqrt(D/g)", column(&OrderRow::time)).add("grains", "1", column(&OrderRow::grains));
    t.add("neighbours", "1", column(&OrderRow::neighbours)).add("q6", "1", column(&OrderRow::q6));
    t.add("crystal_fraction", "1", column(&OrderRow::crystal)).add("interior_grains", "1", column(&OrderRow::interior));
    t.add("interior_crystal_fraction", "1", column(&OrderRow::interior_crystal));
    write_table(out, t,
                provenance_comment("flatchute-bond-order", first) +
                    fmt::format("# local order: neighbours closer than {} (r_i + r_j), solid-like bond d6 > {}, "
                                "crystal-like with >= {} of them; interior {} D from the base, side walls and surface\n",
                                criteria.cutoff, criteria.coherence, criteria.solid_bonds, margin));
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
