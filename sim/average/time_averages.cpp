#include "average/time_averages.hpp"

#include <stdexcept>

#include <cmath>
#include <limits>
#include <vector>

#include "average/steady_state.hpp"

namespace flatchute {
namespace {
constexpr double eps = 1e-9;  // time comparisons of whole numbers of steps (sqrt(D/g))
}

TimeAverages::TimeAverages(const Config& c)
    : config_(c),
      grid_(c.width, c.averaging.height, c.averaging.cell, !c.side_walls),
      sample_every_(c.averaging.sample_every > 0 ? c.steps_per(c.averaging.sample_every, "averaging.sample_every") : 0),
      block_(c.averaging.block),
      open_(grid_, c.length, c.averaging.basal_height) {}

const char* TimeAverages::state_name(State s) {
  switch (s) {
    case State::waiting: return "waiting";
    case State::averaging: return "averaging";
    case State::complete: return "complete";
    case State::stopped: return "stopped";
  }
  return "?";
}

TimeAverages::State TimeAverages::state_named(const std::string& name, const std::string& where) {
  for (const State s : {State::waiting, State::averaging, State::complete, State::stopped})
    if (name == state_name(s)) return s;
  throw std::runtime_error(where + ": unknown averaging state '" + name +
                           "' (waiting, averaging, complete or stopped)");
}

std::int64_t TimeAverages::next_sample(std::int64_t step) const {
  if (!enabled() || state_ == State::complete || state_ == State::stopped) return std::numeric_limits<std::int64_t>::max();
  return (step / sample_every_ + 1) * sample_every_;
}

void TimeAverages::add_walls(const WallForceProfile& stretch) {
  if (state_ != State::averaging || stretch.steps == 0) return;
  open_.add_walls(stretch.normal, stretch.tangential, stretch.steps, 1.0, stretch.bin_width);
}

void TimeAverages::observe_energy(double time, double kinetic_energy, double distance) {
  energy_.push_back({time, kinetic_energy, distance});
  while (energy_.front().time < time - config_.averaging.steady_interval - eps) energy_.pop_front();
}

bool TimeAverages::steady_now(double time) const {
  const double from = time - config_.averaging.steady_interval;
  if (from < -eps || energy_.empty() || energy_.front().time > from + eps) return false;  // not long enough yet
  std::vector<double> t, ke;
  for (const auto& row : energy_) t.push_back(row.time), ke.push_back(row.kinetic_energy);
  return steady_stretch(t.data(), ke.data(), t.size());
}

bool TimeAverages::stopped_now(double time) const {
  if (energy_.empty() || energy_.back().time < time - eps) return false;
  std::vector<double> t, ke, x;
  for (const auto& row : energy_) t.push_back(row.time), ke.push_back(row.kinetic_energy), x.push_back(row.distance);
  return at_rest(t.data(), ke.data(), x.data(), t.size(), rest_interval(config_.averaging.steady_interval));
}

std::optional<std::pair<int, WindowSums>> TimeAverages::sample(std::int64_t step, const Grains& g) {
  if (!is_sample(step)) return std::nullopt;
  const double t = static_cast<double>(step) * config_.dt;
  const AveragingInputs& a = config_.averaging;
  // A flow that stops, before its window or inside it, is a stopped flow: its pile at rest passes
  // the steady-state test and would otherwise be averaged as if it flowed.
  if ((state_ == State::waiting || state_ == State::averaging) && stopped_now(t)) {
    state_ = State::stopped;
    return std::nullopt;
  }
  if (state_ == State::waiting) {
    const bool steady = a.start_steady && steady_now(t);
    if (steady || (!a.start_steady && t >= a.start_time - eps) || (a.start_steady && t >= a.latest_start - eps))
      state_ = State::averaging, window_start_ = t, started_steady_ = steady;
    return std::nullopt;  // a block (t0, t1] starts after its first instant
  }
  if (state_ != State::averaging) return std::nullopt;
  for (std::size_t i = 0; i < g.mobile_count; ++i) {
    const double v[3] = {g.vx[i], g.vy[i], g.vz[i]};
    open_.add_grain(g.y[i], g.z[i], 0.5 * g.diameter[i], v);
  }
  open_.end_sample();
  if (t < window_start_ + (closed_ + 1) * block_ - eps) return std::nullopt;
  std::pair<int, WindowSums> closed{closed_, std::move(open_)};
  open_ = WindowSums(grid_, config_.length, a.basal_height);
  ++closed_;
  if (closed_ * block_ >= a.window - eps) state_ = State::complete;
  return closed;
}

void TimeAverages::restore(const Saved& s, WindowSums open_block) {
  state_ = s.state, window_start_ = s.window_start, started_steady_ = s.started_steady, closed_ = s.closed;
  open_ = std::move(open_block);
}

}  // namespace flatchute
