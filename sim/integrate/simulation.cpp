#include "integrate/simulation.hpp"

#include "neighbor/spatial_sort.hpp"



namespace flatchute {

Simulation::Simulation(const Config& config, Grains grains, std::int64_t step, Restored)
    : config_(config),
      box_(Channel::from(config)),
      grain_grain_(derive_pair_law(config.grain_grain)),
      grain_wall_(derive_pair_law(config.grain_wall)),
      gravity_(gravity_vector(config)),
      grains_(std::move(grains)),
      step_(step) {
  walls_.side_walls = config.side_walls;
  walls_.resize(grains_.size());
  list_.build(grains_, box_, config_.skin);
}

Simulation::Simulation(const Config& config, Grains grains) : Simulation(config, std::move(grains), 0, Restored{}) {
  predicted_.predict(grains_, 0.0);
  compute_forces(0.0, nullptr);
}

// The time step, stage by stage (velocity Verlet; the dashpots see the predicted end-of-step velocity).
void Simulation::step() {
  Lap lap;
  if (config_.sort_every > 0 && step_ % config_.sort_every == 0) sort_grains();
  lap(times_.neighbours);
  half_kick(grains_, 0.5 * config_.dt);
  drift(grains_, box_, config_.dt);
  lap(times_.integrate);
  if (list_.needs_rebuild(grains_, box_)) {
    list_.build(grains_, box_, config_.skin);
    ++rebuilds_;
  }
  lap(times_.neighbours);
  predicted_.predict(grains_, 0.5 * config_.dt);
  compute_forces(config_.dt, &lap);
  half_kick(grains_, 0.5 * config_.dt);
  lap(times_.integrate);
  ++step_;
}

void Simulation::sort_grains() {
  const std::vector<std::uint32_t> order = spatial_order(grains_, box_, 1.0 + config_.polydispersity + config_.skin);
  grains_.permute(order);
  walls_.permute(order);
  list_.build(grains_, box_, config_.skin, &order);
}

void Simulation::compute_forces(double step_dt, Lap* lap) {
  Grains& g = grains_;
  const long n = static_cast<long>(g.size()), mobile = static_cast<long>(g.mobile_count);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const double m = i < mobile ? g.mass[i] : 0.0;  // fixed base grains collect only the grains' forces
    g.fx[i] = m * gravity_.x(), g.fy[i] = m * gravity_.y(), g.fz[i] = m * gravity_.z();
    g.tx[i] = g.ty[i] = g.tz[i] = 0.0;
  }
  if (lap) (*lap)(times_.integrate);
  pairs_.add_forces(g, predicted_, box_, grain_grain_, step_dt, list_);
  if (lap) (*lap)(times_.pairs);
  walls_.add_forces(g, predicted_, box_, grain_wall_, step_dt);
  if (lap) (*lap)(times_.walls);
}

}  // namespace flatchute
