#include "integrate/simulation.hpp"

#include <optional>

#include <omp.h>

#include "neighbor/spatial_sort.hpp"
#include "walls/wall_force_profile.hpp"

namespace flatchute {

namespace {
//! The order a reordering gives the grains (spatial_order, cells as wide as a list's reach).
std::vector<std::uint32_t> reordering_of(const Grains& g, const Config& c) {
  return spatial_order(g, Channel::from(c), 1.0 + c.polydispersity + c.skin);
}
//! The grains of a fresh start, reordered for its first list build, the first reordering's (step 0).
Grains reordered_for_start(const Config& c, Grains g) {
  if (c.sort_every > 0) g.permute(reordering_of(g, c));
  return g;
}
}  // namespace

Simulation::Simulation(const Config& config, Grains grains, std::int64_t step, const Restored& restored,
                       Schedule schedule)
    : config_(config),
      schedule_(schedule),
      box_(Channel::from(config)),
      grain_grain_(derive_pair_law(config.grain_grain, config.contact_model, 0.5)),
      grain_wall_(derive_pair_law(config.grain_wall, config.contact_model, 1.0)),
      integrator_{config.dt, gravity_vector(config)},
      grains_(std::move(grains)),
      pairs_(config.near_skin),
      step_(step),
      last_reordering_(restored.last_reordering) {
  predicted_.resize(grains_.size());
  walls_.side_walls = config.side_walls;
  walls_.near_set.skin = config.near_skin;
  walls_.resize(grains_.size());
  if (restored.list_x.empty()) {
    list_.build(grains_, box_, config_.skin);
  } else {
    Grains at_build = grains_;
    at_build.x = restored.list_x, at_build.y = restored.list_y, at_build.z = restored.list_z;
    list_.build(at_build, box_, config_.skin);
  }
}

Simulation::Simulation(const Config& config, Grains grains, Schedule schedule)
    : Simulation(config, reordered_for_start(config, std::move(grains)), 0,
                 Restored{{}, {}, {}, config.sort_every > 0 ? 0 : -1}, schedule) {
  integrator_.start_first_evaluation(grains_, predicted_);
  on_schedule([this](const Team& team) {
    const Drifts none{{}, pairs_.pack_positions(grains_, 0.0, team.grains(grains_))};
    add_contact_forces(0.0, drifts_.combine(team, none, Drifts::joined).drift, team, nullptr);
  });
}

template <class Stages>
void Simulation::on_schedule(Stages&& stages) {
  const int threads = schedule_ == Schedule::serial ? 1 : omp_get_max_threads();
  threads_.start(threads);
  follow_slabs();
  pairs_.reserve(grains_.size(), threads);
  walls_.reserve(threads);
  drifts_.start(threads);
  if (schedule_ == Schedule::serial) {
    stages(threads_.team());  // outside any region: the calling thread alone, with everything
    return;
  }
#pragma omp parallel
  stages(threads_.team());
}

void Simulation::advance(std::int64_t steps, WallForceProfile* profile, const StepObserver& after_each) {
  if (steps <= 0) return;
  const std::int64_t first = step_;
  const bool open = step_open_;
  on_schedule([&](const Team& team) {
    bool kick_left = open;
    for (std::int64_t s = 0; s < steps; ++s) {
      // No wait between two steps: a thread's next pass reads and writes its own grains only, whose
      // forces are complete once it has added their wall forces (each thread its own), while the
      // others may still be at theirs. The walls' profile of the step before is recorded by the
      // leader in this step, after its first wait.
      take_step(team, first + s, kick_left, s > 0 ? profile : nullptr);
      kick_left = true;
      if (after_each) {
        team.wait();
        if (team.leader()) step_ = first + s + 1, step_open_ = true, after_each(*this);
        team.wait();
        kick_left = step_open_;  // the observer may have closed the step (grains())
      }
    }
    team.wait();  // every thread's walls done
    if (profile && team.leader()) profile->record(walls_);
  });
  step_ = first + steps;
  if (!after_each) step_open_ = true;
}

// The time step, stage by stage (velocity Verlet; the dashpots see the predicted end-of-step velocity):
// every thread goes through every stage, each stage given the part of the work the thread takes,
// and they wait for each other only where one stage reads what another thread wrote in the one before.
// Its closing half kick is left to the next step's pass over the grains, or to grains().
void Simulation::take_step(const Team& team, std::int64_t step, bool open, WallForceProfile* profile) {
  // The leader's stopwatch only: the other threads' clocks would be read for nothing.
  std::optional<Lap> lap;
  if (team.leader()) lap.emplace();
  Lap* stopwatch = lap ? &*lap : nullptr;
  const ReferencePositions built_at{list_.reference_x().data(), list_.reference_y().data(), list_.reference_z().data()};
  const GrainShare mine = team.grains(grains_);
  DisplacementRange moved, drift;
  {
    const WorkTimer work(team);
    moved = integrator_.advance(grains_, box_, open, predicted_, built_at, mine);
    drift = pairs_.pack_positions(grains_, config_.dt, mine);
  }
  // One wait: every thread then holds the same ranges, over all grains.
  const Drifts all = drifts_.combine(team, {moved, drift}, Drifts::joined);
  // Every thread's walls of the step before are done by now (they come before this step's wait), and
  // this step's rewrite the records only after later waits: the leader records them here, its share
  // of the work counting the time.
  if (profile && team.leader()) {
    const WorkTimer work(team);
    profile->record(walls_);
  }
  if (stopwatch) (*stopwatch)(times_.integrate);
  if (list_.needs_rebuild(all.moved)) {
    if (reordering_due(step + 1))
      reorder_grains(team, step + 1);
    else
      rebuild_list(team, nullptr);
    if (team.leader()) ++rebuilds_;  // read between steps only
  }
  if (stopwatch) (*stopwatch)(times_.neighbours);
  add_contact_forces(config_.dt, all.drift, team, stopwatch);
}

void Simulation::follow_slabs() {
  const SlabSchedule& slabs = pairs_.slabs();
  if (!slabs.binned()) return;  // the grains' blocks go by the shares until then
  // A thread's slabs of both colours start at its first even slab.
  WorkShares& shares = threads_.shares();
  shares.follow_slabs(grains_.mobile_count, [&shares, &slabs](int t) {
    return slabs.mobile_grains_before_slab(2 * shares.slabs(t, slabs.slabs_of_colour(0)).begin);
  });
}

bool Simulation::reordering_due(std::int64_t now) const {
  // A function of the step and of the last reordering's (in the checkpoint), so that a resumed run
  // reorders where the uninterrupted one does.
  return config_.sort_every > 0 && last_reordering_ < now / config_.sort_every * config_.sort_every;
}

void Simulation::reorder_grains(const Team& team, std::int64_t now) {
  // Every thread is past the wait after its pass: the leader alone touches the grains here.
  if (team.leader()) {
    order_ = reordering_of(grains_, config_);
    grains_.permute(order_);
    predicted_.permute(order_);
    pairs_.permute(order_);
    walls_.permute(order_);
  }
  team.wait();
  // After the wait: every thread has asked reordering_due by now.
  if (team.leader()) last_reordering_ = now;
  rebuild_list(team, &order_);
}

void Simulation::rebuild_list(const Team& team, const std::vector<std::uint32_t>* previous_index) {
  const VerletList::BuildShare share{team.thread, team.size, team.block(grains_.size()),
                                     team.block(list_.row_count())};
  list_.rebuild(grains_, box_, share, previous_index, [&team] { team.wait(); },
                [&team](auto&& work) { team.single(work); });
}

void Simulation::add_contact_forces(double step_dt, const DisplacementRange& drift, const Team& team, Lap* lap) {
  // Both plans before any force: their bookkeeping is written in the wait after the pair forces. The
  // plain serial path gathers the walls' near grains at every evaluation.
  const PairForces::Plan pair_plan = pairs_.plan(drift, list_);
  const FlatWalls::Plan wall_plan = schedule_ == Schedule::serial ? FlatWalls::Plan{true, 0} : walls_.plan(drift);
  add_pair_forces(step_dt, pair_plan, team);
  // Every thread's pair forces in before any wall force; the shares adapt inside this wait, where no
  // thread reads them, and the blocks of grains follow the slabs from the walls on (the next pass
  // takes the same blocks: its grains' wall forces are then its own).
  team.wait([&] {
    pairs_.end_evaluation(pair_plan, list_);
    walls_.follow(wall_plan, team.size);
    threads_.shares().end_step(pairs_.slabs().slabs_of_colour(0));
    follow_slabs();
  });
  if (lap) (*lap)(times_.pairs);
  {
    const WorkTimer work(team);
    walls_.add_forces(grains_, predicted_, box_, grain_wall_, step_dt, wall_plan, team.thread, team.grains(grains_));
  }
  if (lap) (*lap)(times_.walls);
}

void Simulation::add_pair_forces(double step_dt, const PairForces::Plan& plan, const Team& team) {
  if (schedule_ == Schedule::serial) {
    pairs_.add_forces_serially(grains_, predicted_, box_, grain_grain_, step_dt, list_);
    return;
  }
  if (plan.bin) team.single([&] { pairs_.bin_slabs(grains_, list_, box_); });
  WorkTimer work(team);
  PairForces::SlabPass pass = pairs_.start_pass(grains_, predicted_, box_, grain_grain_, step_dt, list_, plan,
                                                team.thread, pairs_.slabs().bands(team));
  pairs_.slabs().for_each_slab(team, work, [&pass](int s, int above) { pass.visit(s, above); },
                               [&pass] { pass.complete(); });
}

}  // namespace flatchute
