#include "integrate/simulation.hpp"

#include "neighbor/spatial_sort.hpp"

namespace flatchute {

Simulation::Simulation(const Config& config, Grains grains, std::int64_t step, const Restored& restored)
    : config_(config),
      box_(Channel::from(config)),
      grain_grain_(derive_pair_law(config.grain_grain)),
      grain_wall_(derive_pair_law(config.grain_wall)),
      integrator_{config.dt, gravity_vector(config)},
      grains_(std::move(grains)),
      pairs_(config.near_skin),
      step_(step) {
  walls_.side_walls = config.side_walls;
  walls_.near_skin = config.near_skin;
  walls_.resize(grains_.size());
  if (restored.list_x.empty()) {
    list_.build(grains_, box_, config_.skin);
  } else {
    Grains at_build = grains_;
    at_build.x = restored.list_x, at_build.y = restored.list_y, at_build.z = restored.list_z;
    list_.build(at_build, box_, config_.skin);
  }
}

Simulation::Simulation(const Config& config, Grains grains) : Simulation(config, std::move(grains), 0, Restored{}) {
  integrator_.start_first_evaluation(grains_, predicted_);
  add_contact_forces(0.0, nullptr);
}

// The time step, stage by stage (velocity Verlet; the dashpots see the predicted end-of-step velocity).
// Its closing half kick is left to the next step's pass over the grains, or to grains().
void Simulation::step() {
  Lap lap;
  if (config_.sort_every > 0 && step_ % config_.sort_every == 0) sort_grains();
  lap(times_.neighbours);
  const ReferencePositions built_at{list_.reference_x().data(), list_.reference_y().data(), list_.reference_z().data()};
  const DisplacementRange moved = integrator_.advance(grains_, box_, step_open_, predicted_, built_at);
  lap(times_.integrate);
  if (list_.needs_rebuild(moved)) {
    list_.build(grains_, box_, config_.skin);
    ++rebuilds_;
  }
  lap(times_.neighbours);
  add_contact_forces(config_.dt, &lap);
  step_open_ = true;
  ++step_;
}

void Simulation::sort_grains() {
  const std::vector<std::uint32_t> order = spatial_order(grains_, box_, 1.0 + config_.polydispersity + config_.skin);
  grains_.permute(order);
  walls_.permute(order);
  list_.build(grains_, box_, config_.skin, &order);
}

void Simulation::add_contact_forces(double step_dt, Lap* lap) {
  Grains& g = grains_;
  const DisplacementRange drift = pairs_.add_forces(g, predicted_, box_, grain_grain_, step_dt, list_);
  if (lap) (*lap)(times_.pairs);
  walls_.add_forces(g, predicted_, box_, grain_wall_, step_dt, drift);
  if (lap) (*lap)(times_.walls);
}

}  // namespace flatchute
