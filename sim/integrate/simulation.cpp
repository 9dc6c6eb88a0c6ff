#include "integrate/simulation.hpp"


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
  compute_forces(0.0);
}

// The time step, stage by stage (velocity Verlet; damping forces use the half-step velocities).
void Simulation::step() {
  half_kick(grains_, 0.5 * config_.dt);
  drift(grains_, box_, config_.dt);
  if (list_.needs_rebuild(grains_, box_)) {
    list_.build(grains_, box_, config_.skin);
    ++rebuilds_;
  }
  predicted_.predict(grains_, 0.5 * config_.dt);
  compute_forces(config_.dt);
  half_kick(grains_, 0.5 * config_.dt);
  ++step_;
}

void Simulation::compute_forces(double step_dt) {
  Grains& g = grains_;
  const long n = static_cast<long>(g.size()), mobile = static_cast<long>(g.mobile_count);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const double m = i < mobile ? g.mass[i] : 0.0;  // fixed base grains collect only the grains' forces
    g.fx[i] = m * gravity_.x(), g.fy[i] = m * gravity_.y(), g.fz[i] = m * gravity_.z();
    g.tx[i] = g.ty[i] = g.tz[i] = 0.0;
  }
  pairs_.evaluate(g, predicted_, box_, grain_grain_, step_dt, list_);
  pairs_.gather(list_, g);
  walls_.add_forces(g, predicted_, box_, grain_wall_, step_dt);
}

}  // namespace flatchute
