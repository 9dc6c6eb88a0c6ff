#pragma once
#include <chrono>
#include <cstdint>
#include <functional>

#include "contact/pair_forces.hpp"
#include "contact/pair_law.hpp"
#include "core/channel.hpp"
#include "core/config.hpp"
#include "core/grains.hpp"
#include "integrate/velocity_verlet.hpp"
#include "neighbor/verlet_list.hpp"
#include "schedule/team.hpp"
#include "walls/flat_walls.hpp"

namespace flatchute {

struct WallForceProfile;

//! \brief Wall-clock seconds spent in each stage of the time step (for --profile; never read by the physics).
struct StageTimes {
  double integrate = 0, neighbours = 0, pairs = 0, walls = 0;
};

//! A stopwatch over the stages: each call adds the seconds since the previous one to `into`.
struct Lap {
  std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now();
  void operator()(double& into) {
    const auto now = std::chrono::steady_clock::now();
    into += std::chrono::duration<double>(now - t).count();
    t = now;
  }
};

//! How the time step is carried out: by the threads of one parallel region each (the run's), or by
//! the calling thread alone through the plain serial pair forces (every listed pair through the
//! contact law, no screen or near sets; the walls' near grains gathered at every evaluation), the
//! statement the threaded one is checked against. The stages and their order are the same; so are
//! the bytes.
enum class Schedule { threaded, serial };

//! \brief The state of a run and its time step. Observers read it through the const accessors.
class Simulation {
 public:
  //! Starts from `grains` at step 0: reorders them (unless integration.sort_every = 0), builds the
  //! neighbour list and evaluates the first forces.
  Simulation(const Config& config, Grains grains, Schedule schedule = Schedule::threaded);
  //! Continues from a checkpointed state: forces, springs and step are taken as given, and the
  //! neighbour list is built at the positions the interrupted run had last built it at, so that the
  //! resumed run rebuilds (and schedules its pair forces) exactly as the uninterrupted one.
  struct Restored {
    std::vector<double> list_x, list_y, list_z;  //!< VerletList reference positions (D)
    std::int64_t last_reordering = -1;            //!< the step of the last reordering (−1: none yet)
  };
  Simulation(const Config& config, Grains grains, std::int64_t step, const Restored& restored,
             Schedule schedule = Schedule::threaded);

  //! One velocity-Verlet step of dt.
  void step() { advance(1); }
  //! Called between two steps of advance, by one thread while the others wait: it may read the
  //! state through the const accessors, and must not throw.
  using StepObserver = std::function<void(const Simulation&)>;
  //! `steps` velocity-Verlet steps of dt in one parallel region (opening a region costs about two
  //! barriers). Each step's wall forces are added to `profile` (if any), in step order, by the end;
  //! `after_each` (if any) is called after each step, with a wait of all the threads around it.
  void advance(std::int64_t steps, WallForceProfile* profile = nullptr, const StepObserver& after_each = {});

  std::int64_t step_index() const { return step_; }
  double time() const { return static_cast<double>(step_) * config_.dt; }
  const Config& config() const { return config_; }
  const Channel& channel() const { return box_; }
  //! The grains at the end of the last step, velocities included.
  const Grains& grains() const {
    if (step_open_) integrator_.close_step(grains_), step_open_ = false;
    return grains_;
  }
  //! The grains' positions, diameters and forces at the end of the last step, without bringing the
  //! velocities to it (they may be half a step behind): for observers that read no velocity.
  const Grains& positions_and_forces() const { return grains_; }
  const VerletList& neighbours() const { return list_; }
  //! Frees the storage the neighbour list keeps for its next build, before outputs are written
  //! (VerletList::release_build_storage); the state does not change.
  void release_build_storage() { list_.release_build_storage(); }
  //! Grain–grain contacts at the last force evaluation.
  std::size_t pair_contact_count() const { return PairForces::contact_count(list_); }
  const FlatWalls& walls() const { return walls_; }
  std::int64_t rebuild_count() const { return rebuilds_; }
  //! The step at whose list build the grains were last reordered in memory (−1: never), for checkpoints.
  std::int64_t last_reordering() const { return last_reordering_; }
  //! Gatherings of the near pairs the screen visits (PairForces).
  std::int64_t near_gathering_count() const { return pairs_.near_gatherings(); }
  std::size_t near_pair_count() const { return pairs_.near_pair_count(); }
  const StageTimes& stage_times() const { return times_; }
  //! How the threads share the work now (for --profile), and shares to start from (tests).
  const WorkShares& work_shares() const { return threads_.shares(); }
  //! Waits of the team that slept on, unrung, after what they waited for came (Doorbell::unrung_wakeups).
  std::uint64_t unrung_wakeups() const { return threads_.barrier().unrung_wakeups() + pairs_.slabs().unrung_wakeups(); }
  void set_work_shares(const std::vector<double>& shares) {
    threads_.shares().set(shares);
    follow_slabs();
  }

  //! For restoring a checkpoint: the springs of pairs and walls (set before the first step).
  VerletList& neighbours_for_restore() { return list_; }
  FlatWalls& walls_for_restore() { return walls_; }

 private:
  //! Pair and wall contacts at the current positions, added to the forces the integrator started
  //! (gravity). The dashpots see the predicted velocities; `step_dt` is the time since the last
  //! evaluation, over which the tangential springs grow (0 for the very first evaluation), and
  //! `drift` the range of the grains' displacements over it. Called by every thread of `team`.
  void add_contact_forces(double step_dt, const DisplacementRange& drift, const Team& team, Lap* lap);
  //! Their pair forces (threaded, or the plain serial path), by every thread of `team` with `plan`.
  void add_pair_forces(double step_dt, const PairForces::Plan& plan, const Team& team);
  //! Runs `stages(team)` on the run's schedule, the per-thread room of the stages sized first: by every
  //! thread of one parallel region, each with its Team, or by the calling thread alone
  //! (Schedule::serial).
  template <class Stages>
  void on_schedule(Stages&& stages);
  //! The threads' blocks of mobile grains from their bands of slabs (WorkShares::follow_slabs), from
  //! the walls of this step on: at the start of a region, and inside the wait after the pair forces,
  //! where no thread reads them.
  void follow_slabs();
  //! The stages of step number `step` (from 0), called by every thread of `team`; `open`: the step
  //! before left its closing half kick to this one. The leader adds the walls' last evaluation (the
  //! step before's) to `profile` (if any) on the way. No thread waits for the others at its end.
  void take_step(const Team& team, std::int64_t step, bool open, WallForceProfile* profile);
  //! Whether the list build at the end of step `now` − 1 reorders the grains: the first build the
  //! list needs once a multiple of `integration.sort_every` steps is reached (a build of its own
  //! would be an extra build of the list for nothing).
  bool reordering_due(std::int64_t now) const;
  //! Reorders the grains in space (neighbours close in memory) between the pass and the pair forces
  //! of step `now` − 1, and builds the list, carrying every contact's history (every thread of `team`).
  void reorder_grains(const Team& team, std::int64_t now);
  //! The list built again by every thread of `team` (after a reordering, from `previous_index`).
  void rebuild_list(const Team& team, const std::vector<std::uint32_t>* previous_index);

  Config config_;
  Schedule schedule_;
  Channel box_;
  PairLaw grain_grain_, grain_wall_;
  VelocityVerlet integrator_;
  // The closing half kick of a step waits for the next step's pass, unless an observer asks for the
  // velocities first (grains() does it then): the state is the same either way, so a const accessor
  // may do it.
  mutable Grains grains_;
  mutable bool step_open_ = false;
  PredictedVelocities predicted_;
  VerletList list_;
  PairForces pairs_;
  FlatWalls walls_;
  std::int64_t step_ = 0, rebuilds_ = 0, last_reordering_ = -1;
  StageTimes times_;
  //! The displacement ranges of a step, since the list's build and since the last evaluation.
  struct Drifts {
    DisplacementRange moved, drift;
    static Drifts joined(const Drifts& a, const Drifts& b) { return {a.moved.joined(b.moved), a.drift.joined(b.drift)}; }
  };
  TeamValues<Drifts> drifts_;
  Threads threads_;  //!< the threads the steps are scheduled on: their barrier and work shares
  //! The order of the last reordering (new index → old), kept for its list build.
  std::vector<std::uint32_t> order_;
};

}  // namespace flatchute
