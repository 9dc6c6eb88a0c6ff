#include "profiles/window.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

namespace flatchute::analysis {

double standard_error(const std::vector<double>& all) {
  std::vector<double> v;
  for (double x : all)
    if (std::isfinite(x)) v.push_back(x);
  if (v.size() < 2) return std::nan("");
  return gsl_stats_sd(v.data(), 1, v.size()) / std::sqrt(static_cast<double>(v.size()));
}

std::pair<double, double> block_mean(const std::vector<double>& v, int blocks) {
  if (v.empty()) return {std::nan(""), std::nan("")};
  const double mean = gsl_stats_mean(v.data(), 1, v.size());
  blocks = std::min<int>(blocks, static_cast<int>(v.size()));
  if (blocks < 2) return {mean, std::nan("")};
  std::vector<double> means;
  for (int b = 0; b < blocks; ++b) {
    const std::size_t lo = v.size() * b / blocks, hi = v.size() * (b + 1) / blocks;
    means.push_back(gsl_stats_mean(v.data() + lo, 1, hi - lo));
  }
  return {mean, standard_error(means)};
}

TimeWindow choose_window(const RunData& run, double length, double from) {
  const Series& s = run.series;
  if (s.time.size() < 2) throw std::runtime_error(fmt::format("{}: the time series has fewer than 2 rows", run.dir));
  TimeWindow w;
  w.end = s.time.back();
  w.start = from >= 0 ? from : std::max(0.0, w.end - length);
  if (!(w.start < w.end))
    throw std::runtime_error(fmt::format("{}: the time window [{}, {}] is empty (the run ends at t = {})", run.dir,
                                         w.start, w.end, w.end));
  std::vector<double> t, ke;
  for (std::size_t k = 0; k < s.time.size(); ++k)
    if (s.time[k] >= w.start - 1e-9) t.push_back(s.time[k]), ke.push_back(s.kinetic_energy[k]);
  if (t.size() < 3) throw std::runtime_error(fmt::format("{}: fewer than 3 series rows in the window [{}, {}]", run.dir, w.start, w.end));
  auto [mean, error] = block_mean(ke, 5);
  w.kinetic_energy = mean, w.kinetic_energy_error = error;
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(t.data(), 1, ke.data(), 1, t.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  // Fluctuations about the linear trend: a flow still accelerating is not an oscillating one.
  const double sd = std::sqrt(sumsq / static_cast<double>(t.size()));
  w.kinetic_energy_cv = mean > 0 ? sd / mean : 0;
  w.drift = std::abs(c1) * (w.end - w.start);
  w.steady = w.drift < 2 * sd || w.drift < 0.02 * mean;
  for (std::size_t k = 0; k < run.snapshots.size(); ++k)
    if (run.snapshot_times[k] > 0 && run.snapshot_times[k] - run.config.snapshot_every >= w.start - 1e-9)
      w.snapshots.push_back(k);
  if (w.snapshots.empty())
    throw std::runtime_error(fmt::format("{}: no snapshot covers an interval inside the window [{}, {}]", run.dir,
                                         w.start, w.end));
  return w;
}

WindowSums::WindowSums(const GridYZ& grid, double length) : all(grid, length), basal(grid, length) {}

void WindowSums::add(const Snapshot& s, double z_basal) {
  all.add(s);
  basal.add(s, z_basal);
  if (wall_steps == 0) {
    wall_bin_width = s.wall_bin_width;
    for (int w = 0; w < 3; ++w) {
      wall_normal[w].assign(s.wall_normal[w].size(), 0.0);
      wall_tangential[w].assign(s.wall_tangential[w].size(), 0.0);
    }
  }
  const double steps = static_cast<double>(s.wall_steps);
  for (int w = 0; w < 3; ++w) {
    if (s.wall_normal[w].size() != wall_normal[w].size())
      throw std::runtime_error("snapshots of one run have different wall binnings");
    for (std::size_t k = 0; k < wall_normal[w].size(); ++k) {
      wall_normal[w][k] += s.wall_normal[w][k] * steps;
      wall_tangential[w][k] += s.wall_tangential[w][k] * steps;
    }
  }
  wall_steps += steps;
}

void WindowSums::merge(const WindowSums& o) {
  all.merge(o.all);
  basal.merge(o.basal);
  if (wall_steps == 0) {
    wall_normal = o.wall_normal, wall_tangential = o.wall_tangential, wall_bin_width = o.wall_bin_width;
  } else {
    for (int w = 0; w < 3; ++w)
      for (std::size_t k = 0; k < wall_normal[w].size(); ++k)
        wall_normal[w][k] += o.wall_normal[w][k], wall_tangential[w][k] += o.wall_tangential[w][k];
  }
  wall_steps += o.wall_steps;
}

double WindowSums::wall_mean(bool normal, int w, std::size_t b, int a) const {
  return (normal ? wall_normal : wall_tangential)[w][3 * b + a] / wall_steps;
}

}  // namespace flatchute::analysis
