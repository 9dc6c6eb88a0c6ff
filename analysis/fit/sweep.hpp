#pragma once
#include <optional>
#include <string>
#include <vector>

#include "io/table.hpp"

namespace flatchute::analysis {

//! \brief The fits across runs (Paper, "Viscoplastic rheology"): Bagnold constants per angle, the
//! collapse, the μ(⟨I⟩) law and ν̄(⟨I⟩) on each branch, the jump between them, θ_min.
struct SweepFits {
  Table bagnold;      //!< one row per flowing run
  Table collapse;     //!< (θ, z', V'_x/A, shape) for every run and height
  Table points;       //!< (θ, ⟨I⟩, μ, ν̄, branch) per run
  Summary parameters; //!< the fitted laws, the transition, θ_min
};

//! Branch of a regime label: 1 convective (convective, oscillating: the paper's 18°), 0 unidirectional
//! (unidirectional-layered, unidirectional), −1 no branch (stopped).
int branch_of(const std::string& regime);

//! Reads every analysis directory (summary.csv + map_yz.csv of flatchute-analyze) and fits. A is fitted
//! to the width-averaged v̄_x(z), the profile ⟨I⟩ is made of. `convective_from`: flowing runs at this
//! angle or above are on the convective branch, those below on the unidirectional one (the paper's
//! assignment of its sweep, its oscillating 18° with the convective points); without it, by label.
SweepFits fit_sweep(const std::vector<std::string>& analysis_dirs, std::optional<double> convective_from = std::nullopt,
                    double z0 = 1.5);
void write_sweep_fits(const std::string& out_dir, const SweepFits& f, const std::string& provenance);

}  // namespace flatchute::analysis
