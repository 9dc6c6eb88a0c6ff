#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/contact_inputs.hpp"

namespace flatchute {

//! \brief Raised for any invalid configuration; the message names the key, the value and what is allowed.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

//! \brief The run's online time averages ([averaging], docs/analysis.md "Online averages").
struct AveragingInputs {
  double sample_every = 0;      //!< sqrt(D/g) between two samples of the grains' moments; 0: no averages
  double block = 100;           //!< sqrt(D/g): a block of the window, written to averages.h5 when it closes
  bool start_steady = true;     //!< the window starts once the flow is steady (else at start_time)
  double start_time = 0;        //!< sqrt(D/g), when !start_steady
  double window = 500;          //!< sqrt(D/g) averaged (the paper's 500)
  double latest_start = 800;    //!< sqrt(D/g): the window starts here at the latest, flagged not steady
  double steady_interval = 200; //!< sqrt(D/g): the trailing interval of the steady-state test
  double cell = 0.25;           //!< grid spacing in y and z (D)
  double height = 40;           //!< top of the grid (D)
  double basal_height = 1.0;    //!< grains with centres below are the basal layer (D)
};

enum class BaseKind { flat, bumpy, bumpy_sparse, bumpy_small, bumpy_random };
//! Fixed grains on the base (core/initial.hpp, add_bumpy_base): any base but the flat plane.
inline bool is_bumpy(BaseKind b) { return b != BaseKind::flat; }
enum class InitialKind { drop, settled, file };

//! \brief The fully resolved run description. Every field has a key in the TOML file (docs/config.md).
struct Config {
  // [run]
  std::uint64_t seed = 1;
  double duration = 100.0;  //!< simulated time of the whole run, sqrt(D/g) (an upper bound with stop_when_averaged)
  bool stop_when_averaged = false;  //!< end the run once its averaging window is complete (or the flow stopped)
  // [geometry]
  double length = 20.0;     //!< period L along x (D)
  double width = 68.0;      //!< gap W between the side walls, or period along y (D)
  double angle_deg = 21.0;  //!< inclination θ (degrees)
  bool side_walls = true;   //!< false: periodic along y (the paper's "PBC along y" runs)
  BaseKind base = BaseKind::flat;
  double gravity = 1.0;     //!< |g| in units of g (0 only for collision tests)
  // [grains]
  double mass_holdup = 4.0;      //!< H̃: grain volume per unit base area (D)
  double polydispersity = 0.10;  //!< p: diameters uniform in [D(1-p), D(1+p)]
  // [contact.grain_grain], [contact.grain_wall]
  ContactInputs grain_grain{2e5, 0.972, 0.25, 0.33};
  ContactInputs grain_wall{2e5, 0.8, 0.35, 0.596};
  // [contact.model]
  ContactModel contact_model;
  // [integration]
  double dt = 1e-4;   //!< time step, sqrt(D/g)
  double skin = 0.3;  //!< Verlet-list skin (D)
  double near_skin = 0.01;  //!< how close to touching a listed pair must be for the screen to visit it (D; speed only)
  std::int64_t sort_every = 1000;  //!< steps between spatial reorderings of the grains (0: never)
  // [initial]
  InitialKind initial = InitialKind::drop;
  std::string initial_file;        //!< CSV or HDF5 grain file when initial = "file"
  double drop_height = 2.0;        //!< height of the lowest grain centres above the base (D)
  double drop_velocity = 0.1;      //!< amplitude of the random initial velocity components, sqrt(gD)
  double drop_jitter = 0.1;        //!< amplitude of the random position jitter (D)
  double stream_velocity = 0.0;    //!< mean velocity along the flow (x) at release, sqrt(gD)
  // [averaging]
  AveragingInputs averaging;
  // [output]
  double snapshot_every = 10.0;    //!< sqrt(D/g)
  double series_every = 0.1;       //!< sqrt(D/g)
  double checkpoint_every = 50.0;  //!< sqrt(D/g); a multiple of snapshot_every
  double wall_bin_width = 0.25;    //!< bin width of the wall-force profiles (D)
  double wall_bin_height = 40.0;   //!< side-wall force profiles cover 0 ≤ z < this (D)

  //! Steps between two events of period `every` (time units); throws unless `every` is a whole number of steps.
  std::int64_t steps_per(double every, const char* key) const;
  std::int64_t total_steps() const { return steps_per(duration, "run.duration"); }
};

//! One documented key of the configuration file.
struct ConfigKeyDoc {
  std::string key, type, default_value, units, allowed, meaning;
};

//! Reads a TOML file, applies `--set key=value` overrides, validates everything.
Config load_config(const std::string& toml_path, const std::vector<std::string>& overrides);
//! The same, from TOML text (tests, and the resolved config stored in checkpoints).
Config parse_config(const std::string& toml_text, const std::vector<std::string>& overrides,
                    const std::string& origin = "<string>");
//! The resolved configuration as TOML text, every key present; parse_config(to_toml(c)) == c.
std::string to_toml(const Config& c);
//! The keys whose values differ, as "key = value in b (not value in a)".
std::vector<std::string> differing_keys(const Config& a, const Config& b);
//! Every key with its default, units and allowed values, in file order (docs/config.md is made from this).
std::vector<ConfigKeyDoc> config_key_docs();
//! Checks relations between keys (time step against the contact duration, periods against the grain size).
void validate(const Config& c);
//! Refuses grains that integration.dt cannot follow (a ConfigError naming `what`): the shortest contact,
//! that of the smallest grains (`d_min`, D), must last at least 20 steps, and the fastest grain
//! (`fastest`: |v| + r|ω|, sqrt(gD)) must not push into a grain of that size by more than a tenth of its
//! diameter (a head-on collision at twice that speed, linear spring: δ = 2 v sqrt(m_eff/k_n)).
void validate_step_resolves(const Config& c, double d_min, double fastest, const std::string& what);

}  // namespace flatchute
