#include "profiles/window.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <gsl/gsl_statistics_double.h>

#include "average/steady_state.hpp"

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

namespace {

//! The fluctuation of the kinetic energy about the window's trend c0 + c1 t, block by block, and how
//! often it crosses the trend.
void describe_fluctuation(TimeWindow& w, const std::vector<double>& t, const std::vector<double>& ke, double c0,
                          double c1, int blocks) {
  blocks = std::min<int>(blocks, static_cast<int>(t.size()));
  for (int b = 0; b < blocks; ++b) {
    const std::size_t lo = t.size() * b / blocks, hi = t.size() * (b + 1) / blocks;
    double sum2 = 0;
    for (std::size_t k = lo; k < hi; ++k) sum2 += std::pow(ke[k] - (c0 + c1 * t[k]), 2);
    w.block_fluctuation.push_back(w.kinetic_energy > 0 ? std::sqrt(sum2 / (hi - lo)) / w.kinetic_energy : 0);
  }
  for (std::size_t k = 1; k < t.size(); ++k)
    w.trend_crossings += (ke[k] - (c0 + c1 * t[k])) * (ke[k - 1] - (c0 + c1 * t[k - 1])) < 0;
}

}  // namespace

TimeWindow energy_window(const RunData& run, double start, double end, int blocks) {
  const Series& s = run.series;
  TimeWindow w;
  w.start = start, w.end = end;
  if (!(w.start < w.end))
    throw std::runtime_error(fmt::format("{}: the time window [{}, {}] is empty (the run ends at t = {})", run.dir,
                                         w.start, w.end, s.time.empty() ? 0.0 : s.time.back()));
  std::vector<double> t, ke;
  for (std::size_t k = 0; k < s.time.size(); ++k)
    if (s.time[k] >= w.start - 1e-9 && s.time[k] <= w.end + 1e-9) t.push_back(s.time[k]), ke.push_back(s.kinetic_energy[k]);
  if (t.size() < 3) throw std::runtime_error(fmt::format("{}: fewer than 3 series rows in the window [{}, {}]", run.dir, w.start, w.end));
  auto [mean, error] = block_mean(ke, 5);
  w.kinetic_energy = mean, w.kinetic_energy_error = error;
  // Fluctuations about the linear trend: a flow still accelerating is not an oscillating one.
  const EnergyTrend trend = energy_trend(t.data(), ke.data(), t.size());
  w.kinetic_energy_cv = mean > 0 ? trend.rms / mean : 0;
  w.drift = trend.drift;
  w.steady = steady_stretch(t.data(), ke.data(), t.size());
  describe_fluctuation(w, t, ke, trend.intercept, trend.slope, blocks);
  return w;
}

TimeWindow choose_window(const RunData& run, double length, double from, int blocks, bool with_last) {
  if (run.series.time.size() < 2) throw std::runtime_error(fmt::format("{}: the time series has fewer than 2 rows", run.dir));
  const double end = run.series.time.back();
  TimeWindow w = energy_window(run, from >= 0 ? from : std::max(0.0, end - length), end, blocks);
  for (std::size_t k = 0; k < run.snapshots.size(); ++k)
    if ((run.snapshot_times[k] > 0 && run.snapshot_times[k] - run.config.snapshot_every >= w.start - 1e-9) ||
        (with_last && k + 1 == run.snapshots.size()))
      w.snapshots.push_back(k);
  if (w.snapshots.empty())
    throw std::runtime_error(fmt::format("{}: no snapshot covers an interval inside the window [{}, {}]", run.dir,
                                         w.start, w.end));
  return w;
}

void add_snapshot(WindowSums& sums, const Snapshot& s) {
  for (std::size_t i = 0; i < s.grain_count(); ++i)
    sums.add_grain(s.position[3 * i + 1], s.position[3 * i + 2], 0.5 * s.diameter[i], &s.velocity[3 * i]);
  sums.end_sample();
  sums.add_walls(s.wall_normal, s.wall_tangential, s.wall_steps, static_cast<double>(s.wall_steps), s.wall_bin_width);
}

}  // namespace flatchute::analysis
