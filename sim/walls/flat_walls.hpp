#pragma once
#include <array>
#include <vector>

#include "contact/pair_law.hpp"
#include "core/channel.hpp"
#include "core/contact_history.hpp"
#include "core/grains.hpp"
#include "core/index_range.hpp"
#include "core/predicted_velocities.hpp"
#include "core/vec3.hpp"
#include "core/walls.hpp"
#include "neighbor/displacement_range.hpp"
#include "neighbor/near_set.hpp"

namespace flatchute {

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
  NearSet near_set;  //!< when to gather the near grains again (its skin: how close to a wall is near, D)
  std::array<std::vector<ContactHistory>, wall_count> history;  //!< each grain's contact history with the wall
  std::array<std::vector<std::uint8_t>, wall_count> touching;  //!< 1 if grain i touched the wall then

  void resize(std::size_t grains);
  //! What the next add_forces will do, from `drift`, the range of the grains' displacements since
  //! the last call (empty for the first one): the same on every thread (no thread writes the
  //! bookkeeping it reads before add_forces).
  using Plan = NearSet::Plan;
  Plan plan(const DisplacementRange& drift) const;
  //! Room for `slots` threads (outside a parallel region, before one).
  void reserve(int slots);
  //! The bookkeeping of an evaluation by `slots` threads with `plan` (by one of them, before or while
  //! they add their forces: add_forces reads none of it).
  void follow(const Plan& plan, int slots);
  //! Adds the wall forces and torques to the grains of `share` (a thread's, its slot of room `slot`),
  //! and keeps their WallContacts. Springs grow with the half-step velocities over `step_dt`; the
  //! dashpots use `now`. For several threads, once every thread's pair forces are added (every
  //! thread has made its plan); it reads and writes only its own grains, so no thread waits for
  //! another here.
  void add_forces(Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law, double step_dt,
                  const Plan& plan, int slot, const GrainShare& share);
  std::size_t contact_count(const Grains& g) const;
  //! Follows a reordering of the grains (Grains::permute).
  void permute(const std::vector<std::uint32_t>& new_to_old);
  //! Gatherings of the near grains so far (for --profile).
  std::int64_t near_gatherings() const { return near_gatherings_; }
  //! Calls `visit(contact)` for each WallContact of the last add_forces: the walls' contacts in grain
  //! order and, for one grain, in wall order, then the fixed grains in grain order (the threads'
  //! blocks of grains are in thread order). It reads only what add_forces wrote for it, not the
  //! grains: it may run while the next step moves them, until that step's add_forces.
  template <class Visit>
  void for_each_contact(Visit visit) const {
    for (int t = 0; t < gathered_for_; ++t)
      for (const WallContact& touched : contacts_[static_cast<std::size_t>(t)].touched) visit(touched);
    for (int t = 0; t < gathered_for_; ++t)
      for (const WallContact& fixed : contacts_[static_cast<std::size_t>(t)].fixed_grains) visit(fixed);
  }

 private:
  //! The near grains of the mobile grains `own`, into slot `slot`'s list.
  void gather_near_grains(const Grains& g, const Channel& box, int slot, IndexRange own);
  //! The near grains, one ascending list per thread that gathered them (their blocks of the grains,
  //! in thread order).
  struct alignas(64) NearGrains {
    std::vector<std::uint32_t> grains;  //!< ascending
    std::size_t begin = 0, end = 0;     //!< the block they were gathered from
  };
  std::vector<NearGrains> near_;
  int gathered_for_ = 0;  //!< how many threads they were
  //! Per thread: room for the (grain, wall) pairs that touch or touched before, as i << 2 | wall
  //! (the screen's), and the last evaluation's WallContacts: those pairs that touched, in the same
  //! order, and the fixed grains of the thread's block. They carry their own copy of what the profile
  //! bins, so that the thread recording it reads one short array per thread, not the grains another
  //! core has just written.
  struct alignas(64) Contacts {
    std::vector<std::uint32_t> pairs;
    std::vector<WallContact> touched, fixed_grains;
    std::vector<Vec3> torque_per_radius;  //!< of each touched contact, for the scatter (mg)
  };
  // An evaluation, as the pairs': screen -> evaluate -> scatter.
  //! The (grain, wall) pairs of the near grains `near` that touch or touched at the last evaluation,
  //! into `mine.pairs`; returns how many.
  std::size_t screen(const Grains& g, const Channel& box, const std::vector<std::uint32_t>& near, Contacts& mine) const;
  //! The contact law on the first `count` of them: their histories and flags written, the touching
  //! ones' forces kept in `mine` (touched, torque_per_radius).
  void evaluate(const Grains& g, const PredictedVelocities& now, const Channel& box, const PairLaw& law,
                double step_dt, Contacts& mine, std::size_t count);
  //! Their forces and torques added to their grains, in the order they were evaluated.
  static void scatter(Grains& g, const Contacts& mine);
  std::vector<Contacts> contacts_;
  bool near_valid_ = false;  //!< false after a reordering: gather whatever the plan
  std::int64_t near_gatherings_ = 0;
};

}  // namespace flatchute
