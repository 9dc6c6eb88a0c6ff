#pragma once
#include <array>
#include <vector>

#include "contact/pair_law.hpp"
#include "contact/slab_band.hpp"
#include "core/channel.hpp"
#include "core/grains.hpp"
#include "core/team.hpp"
#include "core/vec3.hpp"
#include "integrate/velocity_verlet.hpp"
#include "neighbor/displacement_range.hpp"

namespace flatchute {

//! The flat frictional planes: the base z = 0 and the side walls y = 0 ("left") and y = W ("right").
enum WallId { base_wall = 0, left_wall = 1, right_wall = 2 };
constexpr int wall_count = 3;

//! A grain touching a wall at the last evaluation, or a fixed grain of a bumpy base, as the walls'
//! force profile wants it.
struct WallContact {
  std::uint32_t grain;
  int wall;            //!< WallId (base_wall for a fixed grain)
  Vec3 centre;         //!< the grain's centre then (D)
  Vec3 force_on_wall;  //!< the grain's force on the wall, or the force a fixed grain received (mg)
};

//! \brief Contact state of every grain with every flat wall.
//!
//! A wall is a body of infinite mass, zero velocity and zero radius: it goes through the same
//! contact law as a grain pair (Paper: "This whole approach is repeated for grain-wall
//! interactions with a different set of parameters"), with its own tangential spring per grain.
//!
//! Only the near grains are looked at: those within `near_skin` of a wall, or touching one, when they
//! were last gathered. They are gathered again after a reordering and once the steps since may have
//! brought a grain closer to a wall by more than near_skin (the sum of the steps' largest displacement
//! across the flow): until then a grain left out cannot touch a wall, so the forces are those of a
//! look at every grain, whatever near_skin.
struct FlatWalls {
  bool side_walls = true;
  double near_skin = 0;  //!< (D)
  std::array<std::vector<Vec3>, wall_count> spring;         //!< tangential spring per grain (D)
  std::array<std::vector<std::uint8_t>, wall_count> touching;  //!< 1 if grain i touched the wall then

  void resize(std::size_t grains);
  //! What the next add_forces will do, from `drift`, the range of the grains' displacements since
  //! the last call (empty for the first one): the same on every thread (no thread writes the
  //! bookkeeping it reads before add_forces).
  struct Plan {
    bool gather;     //!< gather the near grains again
    double closing;  //!< closing_since_gathered_ after this evaluation (D)
  };
  Plan plan(const DisplacementRange& drift) const;
  //! Room for `threads` threads (outside a parallel region, before one).
  void reserve(int threads);
  //! Adds the wall forces and torques to the mobile grains' force arrays, and keeps the WallContacts
  //! of evaluation number `evaluation` (the step it ends). Springs grow with the half-step velocities
  //! over `step_dt`; the dashpots use `now`. Called by every thread of `team` once every thread's pair
  //! forces are added (every thread has made its plan), for the near grains of its block that
  //! add_early_forces left; no thread waits for another here (the next step's first wait, or the
  //! region's end, does).
  void add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law, double step_dt,
                  const Plan& plan, const Team& team, std::int64_t evaluation);
  //! The same, before the other threads' pair forces are in, for the next few of this thread's near
  //! grains (block `own`, which must be the block add_forces will have) that `ready` holds: those whose
  //! pair terms are all in (PairForces::own_terms). A thread calls it while it waits for the others
  //! (Team::wait), with no other call of the evaluation before; returns whether near grains are left.
  //! Each grain's wall terms still come after all its pair terms, so the forces are the same bytes
  //! however many grains went through here.
  bool add_early_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                        double step_dt, const Plan& plan, Team::Block own, int thread, std::int64_t evaluation,
                        const SlabBand& ready);
  std::size_t contact_count(const Grains& g) const;
  //! Follows a reordering of the grains (Grains::permute).
  void permute(const std::vector<std::uint32_t>& new_to_old);
  //! Gatherings of the near grains so far (for --profile).
  std::int64_t near_gatherings() const { return near_gatherings_; }
  //! Near grains whose wall forces went through add_early_forces so far (for --profile and tests).
  std::int64_t early_grains() const {
    std::int64_t n = 0;
    for (const Contacts& c : contacts_) n += c.early_grains;
    return n;
  }
  //! Calls `visit(contact)` for each WallContact of the last add_forces: the walls' contacts in grain
  //! order and, for one grain, in wall order, then the fixed grains in grain order (the threads'
  //! blocks of grains are in thread order). It reads only what add_forces wrote for it, not the
  //! grains: it may run while the next step moves them, until that step's add_forces.
  template <class Visit>
  void for_each_contact(Visit visit) const {
    const auto parity = static_cast<std::size_t>(latest_evaluation_ & 1);
    for (int t = 0; t < gathered_for_; ++t) {
      // A thread's grains went through add_early_forces or add_forces, each in grain order: merged.
      const Records& r = contacts_[static_cast<std::size_t>(t)].records[parity];
      auto early = r.early.begin(), late = r.late.begin();
      while (early != r.early.end() || late != r.late.end()) {
        const bool take_early = late == r.late.end() || (early != r.early.end() && early->grain < late->grain);
        visit(*(take_early ? early++ : late++));
      }
    }
    for (int t = 0; t < gathered_for_; ++t)
      for (const WallContact& fixed : contacts_[static_cast<std::size_t>(t)].records[parity].fixed_grains) visit(fixed);
  }

 private:
  //! The near grains of block `own`, into thread `thread`'s list, when `plan` asks for it or the
  //! block is not the one they were gathered from (another team, or other shares).
  void gather_if_due(const Grains& g, const Channel& box, const Plan& plan, Team::Block own, int thread);
  //! The (grain, wall) contacts of `grains`, in that order: their forces added, their WallContacts
  //! appended to `records`.
  void add_contacts(const std::vector<std::uint32_t>& grains, Grains& g, const PredictedVelocities& now,
                    const Channel& box, const PairLaw& law, double step_dt, std::vector<std::uint32_t>& pairs,
                    std::vector<WallContact>& records);
  //! The near grains, one ascending list per thread of the team that gathered them (their blocks of
  //! the grains, in thread order).
  struct alignas(64) NearGrains {
    std::vector<std::uint32_t> grains;  //!< ascending
    std::size_t begin = 0, end = 0;     //!< the block they were gathered from
  };
  std::vector<NearGrains> near_;
  int gathered_for_ = 0;  //!< the size of that team
  //! An evaluation's WallContacts of one thread: the walls' contacts of the grains that went through
  //! add_early_forces and of those that went through add_forces, and the fixed grains of its block.
  //! They carry their own copy of what the profile bins, so that the thread recording it reads short
  //! arrays, not the grains another core has just written.
  struct Records {
    std::vector<WallContact> early, late, fixed_grains;
  };
  //! Per thread: room for the (grain, wall) pairs that touch or touched before, as i << 2 | wall (the
  //! screen's) and for a list of grains; which near grains add_early_forces looked at, and which of
  //! them it took; and the Records of the last two evaluations (by the evaluation's parity: a thread
  //! may write the next one's while the leader records the last one's).
  struct alignas(64) Contacts {
    std::vector<std::uint32_t> pairs, grains;
    std::vector<std::uint8_t> taken_early;  //!< per near grain looked at early: 1 if taken
    std::size_t looked_early = 0;           //!< near grains looked at early in `early_evaluation`
    std::int64_t early_evaluation = -1;
    std::int64_t early_grains = 0;
    Records records[2];
  };
  std::vector<Contacts> contacts_;
  std::int64_t latest_evaluation_ = -1;  //!< written by the leader after its add_forces
  bool near_valid_ = false;
  double closing_since_gathered_ = 0;  //!< (D)
  std::int64_t near_gatherings_ = 0;
};

}  // namespace flatchute
