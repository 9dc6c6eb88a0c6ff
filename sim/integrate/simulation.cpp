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
  compute_forces(0.0, 0.0, nullptr);
}

// The time step, stage by stage (velocity Verlet; the dashpots see the predicted end-of-step velocity).
void Simulation::step() {
  Lap lap;
  if (config_.sort_every > 0 && step_ % config_.sort_every == 0) sort_grains();
  lap(times_.neighbours);
  kick_and_drift(grains_, box_, 0.5 * config_.dt, config_.dt);
  lap(times_.integrate);
  if (list_.needs_rebuild(grains_, box_)) {
    list_.build(grains_, box_, config_.skin);
    ++rebuilds_;
  }
  lap(times_.neighbours);
  compute_forces(0.5 * config_.dt, config_.dt, &lap);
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

void Simulation::compute_forces(double predict_h, double step_dt, Lap* lap) {
  Grains& g = grains_;
  predicted_.predict_and_start_forces(g, predict_h, gravity_);
  if (lap) (*lap)(times_.integrate);
  pairs_.add_forces(g, predicted_, box_, grain_grain_, step_dt, list_);
  if (lap) (*lap)(times_.pairs);
  walls_.add_forces(g, predicted_, box_, grain_wall_, step_dt);
  if (lap) (*lap)(times_.walls);
}

}  // namespace flatchute
