#pragma once

namespace flatchute {

//! \brief When to gather a near set again: the pairs (or grains and walls) within `skin` of touching
//! at a gathering are the only ones that can touch until the steps since have brought some of them
//! closer by more than `skin`. It sums each step's bound on that closing (D) and says when the sum
//! passes the skin: the pair forces (near pairs) and the walls (near grains) use one each. (The
//! Verlet list's own rebuild test measures the displacement since its build directly instead:
//! VerletList::needs_rebuild.)
struct NearSet {
  double skin = 0;     //!< (D)
  double closing = 0;  //!< the sum of the steps' bounds since the last gathering (D)

  //! What an evaluation does: gather again, and the sum after it.
  struct Plan {
    bool gather;
    double closing;  //!< (D)
  };
  //! The plan after a step that brought things closer by at most `step_closing` (D); `invalid`: the
  //! set must be gathered whatever the sum (the grains were reordered, the list rebuilt).
  Plan plan(double step_closing, bool invalid) const {
    const double sum = closing + step_closing;
    const bool gather = invalid || sum > skin;
    return {gather, gather ? 0 : sum};
  }
  //! Keeps the plan's sum (once every thread has read the last one).
  void follow(const Plan& p) { closing = p.closing; }
};

}  // namespace flatchute
