#pragma once
#include <array>

#include "core/vec3.hpp"

namespace flatchute {

//! \brief One field of a contact's history as a checkpoint stores it: a dataset NAME, its units and
//! how many components it has.
struct HistoryField {
  const char* name;
  const char* units;
  int components;
};

//! \brief What one contact keeps from a force evaluation to the next: the history its law carries over.
//!
//! The paper's law keeps the tangential spring. The neighbour list (ContactList), the walls and the
//! checkpoint (io/contact_histories.hpp) need only what this record says of itself: its fields in
//! order (`fields`, as `values` doubles), how it reads with its two bodies swapped, and whether it
//! holds anything. A law with another history (a rolling spring, a Hertzian contact's area) brings a
//! record of the same shape; the list and the checkpoint carry it unchanged (docs/model.md, "Adding
//! a contact model").
struct ContactHistory {
  Vec3 spring = Vec3::Zero();  //!< the tangential spring s (D)

  static constexpr std::array<HistoryField, 1> fields{{{"spring", "D", 3}}};
  static constexpr int values = 3;
  //! The same contact seen from its other body: the spring is a relative displacement of the first
  //! body's contact point, so it changes sign with the order.
  ContactHistory swapped() const { return {Vec3(-spring)}; }
  //! A contact that has never touched, or has just parted, holds none.
  bool empty() const { return spring == Vec3::Zero(); }
  void write_values(double* out) const { out[0] = spring.x(), out[1] = spring.y(), out[2] = spring.z(); }
  static ContactHistory from_values(const double* in) { return {Vec3(in[0], in[1], in[2])}; }
};
// The pair loop reads the list's histories as one flat array of doubles (the gathers need plain offsets).
static_assert(sizeof(ContactHistory) == ContactHistory::values * sizeof(double));

}  // namespace flatchute
