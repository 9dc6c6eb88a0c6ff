#include "core/config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>


namespace flatchute {
namespace {

std::string real_literal(double x) {
  std::string s = fmt::format("{}", x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a TOML float
  return s;
}

//! A TOML basic string: quotes, backslashes and control characters (a newline from --set) escaped, so
//! that config.toml always reads back to the same value.
std::string string_literal(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto code = static_cast<unsigned char>(ch);
    if (code < 0x20 || code == 0x7F) {
      out += fmt::format("\\u{:04X}", code);
      continue;
    }
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

//! One key of the schema: how to read it, how to print it, and its documentation.
struct KeySpec {
  std::string key, type, units, allowed, meaning;
  std::function<void(Config&, const toml::node&)> read;
  std::function<std::string(const Config&)> print;
};

[[noreturn]] void reject(const std::string& key, const std::string& value, const std::string& allowed) {
  throw ConfigError(fmt::format("config key '{}' = {} is not allowed: {}", key, value, allowed));
}

std::string node_text(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  std::string text() const {
    return fmt::format("{}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  }
  bool contains(double x) const {
    return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
};
constexpr double inf = std::numeric_limits<double>::infinity();

KeySpec real_key(std::string key, std::function<double&(Config&)> field, Range range, std::string units,
                 std::string meaning) {
  KeySpec k{key, "float", units, "a number in " + range.text(), meaning, {}, {}};
  k.read = [key, field, range](Config& c, const toml::node& n) {
    if (!n.is_number()) reject(key, node_text(n), "a number is required");
    double x = n.value<double>().value();
    if (!range.contains(x)) reject(key, node_text(n), "a number in " + range.text() + " is required");
    field(c) = x;
  };
  k.print = [field](const Config& c) { return real_literal(field(const_cast<Config&>(c))); };
  return k;
}

KeySpec bool_key(std::string key, std::function<bool&(Config&)> field, std::string meaning) {
  KeySpec k{key, "boolean", "", "true or false", meaning, {}, {}};
  k.read = [key, field](Config& c, const toml::node& n) {
    if (!n.is_boolean()) reject(key, node_text(n), "true or false is required");
    field(c) = n.value<bool>().value();
  };
  k.print = [field](const Config& c) { return field(const_cast<Config&>(c)) ? "true" : "false"; };
  return k;
}

template <class Enum>
KeySpec choice_key(std::string key, std::function<Enum&(Config&)> field,
                   std::vector<std::pair<std::string, Enum>> choices, std::string meaning) {
  std::string allowed;
  for (auto& [name, value] : choices) allowed += (allowed.empty() ? "" : " or ") + string_literal(name);
  KeySpec k{key, "string", "", allowed, meaning, {}, {}};
  k.read = [key, field, choices, allowed](Config& c, const toml::node& n) {
    if (!n.is_string()) reject(key, node_text(n), allowed + " is required");
    for (auto& [name, value] : choices)
      if (name == n.value<std::string>().value()) {
        field(c) = value;
        return;
      }
    reject(key, node_text(n), allowed + " is required");
  };
  k.print = [field, choices](const Config& c) {
    for (auto& [name, value] : choices)
      if (value == field(const_cast<Config&>(c))) return string_literal(name);
    return std::string("\"?\"");
  };
  return k;
}

void add_contact_keys(std::vector<KeySpec>& keys, const std::string& table,
                      ContactInputs Config::*member, const std::string& who) {
  auto f = [member](double ContactInputs::*field) {
    return [member, field](Config& c) -> double& { return (c.*member).*field; };
  };
  keys.push_back(real_key(table + ".stiffness_normal", f(&ContactInputs::stiffness_normal), {0, inf, true, true},
                          "mg/D", "normal spring stiffness k_n, " + who));
  keys.push_back(real_key(table + ".restitution_normal", f(&ContactInputs::restitution_normal), {0, 1, true, false},
                          "", "normal restitution coefficient e_n, " + who));
  keys.push_back(real_key(table + ".restitution_tangential", f(&ContactInputs::restitution_tangential),
                          {0, 1, true, false}, "", "tangential restitution coefficient e_t, " + who));
  keys.push_back(real_key(table + ".friction", f(&ContactInputs::friction), {0, inf, false, true}, "",
                          "Coulomb friction coefficient μ, " + who));
}

//! The readings of the contact law (ContactModel), each a choice between flatchute's and LAMMPS's.
void add_contact_model_keys(std::vector<KeySpec>& keys) {
  auto key = [&](const std::string& name, bool ContactModel::*field, const std::string& ours,
                 const std::string& lammps, const std::string& meaning) {
    keys.push_back(choice_key<bool>("contact.model." + name,
                                    [field](Config& c) -> bool& { return c.contact_model.*field; },
                                    {{ours, false}, {lammps, true}}, meaning + " (\"" + lammps + "\": LAMMPS's)"));
  };
  key("sliding_spring", &ContactModel::spring_excludes_dashpot, "whole_force", "force_minus_dashpot",
      "when a contact slides, the tangential spring holds the whole capped force, or the capped force minus the dashpot");
  key("spring_turn", &ContactModel::spring_projected, "rotate", "project",
      "the tangential spring is turned into the tangent plane keeping its length, or projected onto it (shortened)");
  key("dashpot_velocity", &ContactModel::dashpot_half_step, "predicted", "half_step",
      "the dashpots see the velocity predicted at the force's time, or the half-step velocity");
  key("damping", &ContactModel::damping_proportional_to_mass, "restitution", "mean_pair",
      "dashpots scaled so that every pair restitutes e exactly (∝ sqrt(m_eff)), or ∝ m_eff, exact for the mean pair");
}

//! [averaging]: the run's online time averages (AveragingInputs).
void add_averaging_keys(std::vector<KeySpec>& k) {
  auto real = [&](const std::string& name, double AveragingInputs::*field, Range range, const std::string& units,
                  const std::string& meaning) {
    k.push_back(real_key("averaging." + name, [field](Config& c) -> double& { return c.averaging.*field; }, range,
                         units, meaning));
  };
  real("sample_every", &AveragingInputs::sample_every, {0, inf, false, true}, "sqrt(D/g)",
       "interval between two samples of the grains' moments into the time averages (a multiple of "
       "output.series_every); 0: no online averages");
  real("block", &AveragingInputs::block, {0, inf, true, true}, "sqrt(D/g)",
       "length of a block of the averaging window (a multiple of sample_every): the error bars' unit, written to "
       "averages.h5 when it closes");
  KeySpec start{"averaging.start", "string or float", "sqrt(D/g)", "\"steady\" or a number in [0, inf)",
                "when the window starts: once the kinetic energy passes the steady-state test over the trailing "
                "steady_interval, or at this time", {}, {}};
  start.read = [](Config& c, const toml::node& n) {
    if (n.is_string() && n.value<std::string>().value() == "steady") {
      c.averaging.start_steady = true;
      return;
    }
    if (!n.is_number() || !(n.value<double>().value() >= 0))
      reject("averaging.start", node_text(n), "\"steady\" or a number in [0, inf) is required");
    c.averaging.start_steady = false, c.averaging.start_time = n.value<double>().value();
  };
  start.print = [](const Config& c) {
    return c.averaging.start_steady ? std::string("\"steady\"") : real_literal(c.averaging.start_time);
  };
  k.push_back(start);
  real("window", &AveragingInputs::window, {0, inf, true, true}, "sqrt(D/g)",
       "duration averaged, in whole blocks (the paper's 500)");
  real("latest_start", &AveragingInputs::latest_start, {0, inf, false, true}, "sqrt(D/g)",
       "with start = \"steady\": the window starts here at the latest, flagged not steady (ours: the paper gives no such time)");
  real("steady_interval", &AveragingInputs::steady_interval, {0, inf, true, true}, "sqrt(D/g)",
       "trailing interval of the steady-state test (long enough to tell a plateau from a slow decay: >= 200 "
       "near the smallest angles)");
  real("cell", &AveragingInputs::cell, {0, inf, true, true}, "D", "grid spacing of the averages in y and z");
  real("height", &AveragingInputs::height, {0, inf, true, true}, "D", "top of the averages' grid");
  real("basal_height", &AveragingInputs::basal_height, {0, inf, false, true}, "D",
       "grains with centres below this are the basal layer (its own sums)");
}

//! The integration keys: the time step, the neighbour lists, the reorderings.
void add_integration_keys(std::vector<KeySpec>& k) {
  k.push_back(real_key("integration.dt", [](Config& c) -> double& { return c.dt; }, {0, inf, true, true},
                       "sqrt(D/g)", "time step of the velocity-Verlet scheme (at most 1/20 of the contact duration)"));
  k.push_back(real_key("integration.skin", [](Config& c) -> double& { return c.skin; }, {0, inf, true, true},
                       "D", "Verlet-list skin; the list is rebuilt when a grain has moved half of it relative to the mean flow"));
  k.push_back(real_key("integration.near_skin", [](Config& c) -> double& { return c.near_skin; },
                       {0, inf, false, true}, "D",
                       "the screen visits the listed pairs within this of touching, gathered again once pairs may have "
                       "closed in by as much (speed only: the results are the same bytes for any value)"));
  KeySpec sort{"integration.sort_every", "integer", "steps", "an integer in [0, 10^9]",
               "spatial reorderings of the grains in memory: one at the first list build after each multiple of this "
               "many steps (speed only; 0: never)", {}, {}};
  sort.read = [](Config& c, const toml::node& n) {
    if (!n.is_integer() || n.value<std::int64_t>().value() < 0 || n.value<std::int64_t>().value() > 1000000000)
      reject("integration.sort_every", node_text(n), "an integer in [0, 10^9] is required");
    c.sort_every = n.value<std::int64_t>().value();
  };
  sort.print = [](const Config& c) { return fmt::format("{}", c.sort_every); };
  k.push_back(sort);
}

//! The initial state's keys: the drop, the settled start, a grain file.
void add_initial_keys(std::vector<KeySpec>& k) {
  k.push_back(choice_key<InitialKind>("initial.kind", [](Config& c) -> InitialKind& { return c.initial; },
                                      {{"drop", InitialKind::drop}, {"settled", InitialKind::settled}, {"file", InitialKind::file}},
                                      "drop: a loose agitated assembly dropped near the base; settled: that drop settled "
                                      "at θ = 0 until at rest, then tilted (the lowest-energy start); file: read initial.file"));
  KeySpec file{"initial.file", "string", "", "a path (CSV or HDF5), required when initial.kind = \"file\"",
               "grain file: id?, diameter, position, velocity, angular velocity per grain", {}, {}};
  file.read = [](Config& c, const toml::node& n) {
    if (!n.is_string()) reject("initial.file", node_text(n), "a string (path) is required");
    c.initial_file = n.value<std::string>().value();
  };
  file.print = [](const Config& c) { return string_literal(c.initial_file); };
  k.push_back(file);
  k.push_back(real_key("initial.drop_height", [](Config& c) -> double& { return c.drop_height; },
                       {0, inf, false, true}, "D", "height of the lowest grain centres above the base (above the bumps' tops, z = D/2, on a bumpy base)"));
  k.push_back(real_key("initial.drop_velocity", [](Config& c) -> double& { return c.drop_velocity; },
                       {0, inf, false, true}, "sqrt(gD)", "amplitude of the uniform random velocity components"));
  k.push_back(real_key("initial.drop_jitter", [](Config& c) -> double& { return c.drop_jitter; },
                       {0, inf, false, true}, "D", "amplitude of the uniform random position jitter"));
  k.push_back(real_key("initial.stream_velocity", [](Config& c) -> double& { return c.stream_velocity; },
                       {0, inf, false, true}, "sqrt(gD)",
                       "mean velocity along the flow given to every dropped grain (a plug flow; keep its energy below the steady one's)"));
}

const std::vector<KeySpec>& schema() {
  static const std::vector<KeySpec> keys = [] {
    std::vector<KeySpec> k;
    KeySpec seed{"run.seed", "integer", "", "an integer in [0, 2^63)",
                 "seed of every random draw (diameters, initial positions and velocities)", {}, {}};
    seed.read = [](Config& c, const toml::node& n) {
      if (!n.is_integer() || n.value<std::int64_t>().value() < 0)
        reject("run.seed", node_text(n), "an integer in [0, 2^63) is required");
      c.seed = static_cast<std::uint64_t>(n.value<std::int64_t>().value());
    };
    seed.print = [](const Config& c) { return fmt::format("{}", c.seed); };
    k.push_back(seed);
    k.push_back(real_key("run.duration", [](Config& c) -> double& { return c.duration; }, {0, inf, true, true},
                         "sqrt(D/g)", "simulated time of the whole run (its upper bound with run.stop_when_averaged)"));
    k.push_back(bool_key("run.stop_when_averaged", [](Config& c) -> bool& { return c.stop_when_averaged; },
                         "end the run once its averaging window is complete, or once the flow has stopped (before "
                         "its window or inside it)"));
    k.push_back(real_key("geometry.length", [](Config& c) -> double& { return c.length; }, {0, inf, true, true},
                         "D", "period L of the channel along the flow (x)"));
    k.push_back(real_key("geometry.width", [](Config& c) -> double& { return c.width; }, {0, inf, true, true},
                         "D", "gap W between the side walls (or period along y without side walls)"));
    k.push_back(real_key("geometry.angle_deg", [](Config& c) -> double& { return c.angle_deg; },
                         {-90, 90, false, false}, "degree", "inclination θ of the channel"));
    k.push_back(bool_key("geometry.side_walls", [](Config& c) -> bool& { return c.side_walls; },
                         "flat frictional side walls at y = 0 and y = W; false makes y periodic"));
    k.push_back(choice_key<BaseKind>("geometry.base", [](Config& c) -> BaseKind& { return c.base; },
                                     {{"flat", BaseKind::flat}, {"bumpy", BaseKind::bumpy},
                                      {"bumpy_sparse", BaseKind::bumpy_sparse}, {"bumpy_small", BaseKind::bumpy_small},
                                      {"bumpy_random", BaseKind::bumpy_random}},
                                     "flat frictional base, or fixed grains glued on the plane, centres on it, on a "
                                     "triangular lattice: bumpy (D grains, spacing D), bumpy_sparse (D grains, spacing "
                                     "1.5 D), bumpy_small (D/2 grains, spacing D/2); or bumpy_random: the bottom layer "
                                     "of a random pack (H̃ = 2, the run's diameters) settled on the plane"));
    k.push_back(real_key("geometry.gravity", [](Config& c) -> double& { return c.gravity; }, {0, inf, false, true},
                         "g", "magnitude of gravity (1 in reduced units; 0 only for collision tests)"));
    k.push_back(real_key("grains.mass_holdup", [](Config& c) -> double& { return c.mass_holdup; },
                         {0, inf, true, true}, "D", "mass holdup H̃: grain volume per unit base area; sets N"));
    k.push_back(real_key("grains.polydispersity", [](Config& c) -> double& { return c.polydispersity; },
                         {0, 1, false, true}, "", "p: diameters uniform in [D(1-p), D(1+p)]"));
    add_contact_keys(k, "contact.grain_grain", &Config::grain_grain, "grain-grain");
    add_contact_keys(k, "contact.grain_wall", &Config::grain_wall, "grain-wall (base and side walls)");
    add_contact_model_keys(k);
    add_integration_keys(k);
    add_initial_keys(k);
    k.push_back(real_key("output.snapshot_every", [](Config& c) -> double& { return c.snapshot_every; },
                         {0, inf, true, true}, "sqrt(D/g)", "interval between HDF5 snapshots"));
    k.push_back(real_key("output.series_every", [](Config& c) -> double& { return c.series_every; },
                         {0, inf, true, true}, "sqrt(D/g)", "interval between rows of the time series"));
    k.push_back(real_key("output.checkpoint_every", [](Config& c) -> double& { return c.checkpoint_every; },
                         {0, inf, true, true}, "sqrt(D/g)", "interval between checkpoints (a multiple of snapshot_every)"));
    k.push_back(real_key("output.wall_bin_width", [](Config& c) -> double& { return c.wall_bin_width; },
                         {0, inf, true, true}, "D", "bin width of the wall-force profiles (z on side walls, y on the base)"));
    k.push_back(real_key("output.wall_bin_height", [](Config& c) -> double& { return c.wall_bin_height; },
                         {0, inf, true, true}, "D", "side-wall force profiles cover 0 <= z < this height"));
    add_averaging_keys(k);
    return k;
  }();
  return keys;
}

const KeySpec* find_key(const std::string& key) {
  for (const auto& k : schema())
    if (k.key == key) return &k;
  return nullptr;
}

void read_table(Config& c, const toml::table& t, const std::string& prefix) {
  for (auto&& [name, node] : t) {
    std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (auto* sub = node.as_table()) {
      read_table(c, *sub, key);
      continue;
    }
    const KeySpec* spec = find_key(key);
    if (!spec) throw ConfigError(fmt::format("unknown config key '{}' (docs/config.md lists every key)", key));
    spec->read(c, node);
  }
}

void apply_override(toml::table& root, const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(fmt::format("--set '{}': expected key=value, e.g. geometry.angle_deg=21", assignment));
  std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  if (!find_key(key)) throw ConfigError(fmt::format("--set: unknown config key '{}' (docs/config.md lists every key)", key));
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};  // a bare word is taken as a string
  }
  toml::table* t = &root;
  std::size_t start = 0;
  for (auto dot = key.find('.'); dot != std::string::npos; start = dot + 1, dot = key.find('.', start)) {
    std::string seg = key.substr(start, dot - start);
    if (!t->get_as<toml::table>(seg)) t->insert_or_assign(seg, toml::table{});
    t = t->get_as<toml::table>(seg);
  }
  t->insert_or_assign(key.substr(start), *parsed.get("v"));
}

}  // namespace

std::int64_t Config::steps_per(double every, const char* key) const {
  double n = every / dt;
  // Step indices are 64-bit integers, and times their products with dt: beyond 2⁵³ neither is exact.
  if (!(n < 0x1p53))
    throw ConfigError(fmt::format("config key '{}' = {} is not allowed: it is {:.3g} time steps of integration.dt = {}, "
                                  "and a run counts at most 2^53 ≈ 9.0e15 steps", key, every, n, dt));
  double r = std::round(n);
  if (r < 1 || std::abs(n - r) > 1e-9 * r)
    throw ConfigError(fmt::format("config key '{}' = {} is not allowed: it must be a whole number (≥ 1) of time steps "
                                  "integration.dt = {}", key, every, dt));
  return static_cast<std::int64_t>(r);
}

Config parse_config(const std::string& toml_text, const std::vector<std::string>& overrides,
                    const std::string& origin) {
  toml::table root;
  try {
    root = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << e;
    throw ConfigError(fmt::format("{}: not valid TOML: {}", origin, os.str()));
  }
  for (const auto& o : overrides) apply_override(root, o);
  Config c;
  read_table(c, root, "");
  validate(c);
  return c;
}

Config load_config(const std::string& toml_path, const std::vector<std::string>& overrides) {
  if (!std::filesystem::is_regular_file(toml_path))
    throw ConfigError(fmt::format("config file '{}' {}", toml_path,
                                  std::filesystem::exists(toml_path) ? "is not a regular file (a directory?)" : "does not exist"));
  std::ifstream in(toml_path);
  if (!in) throw ConfigError(fmt::format("cannot read config file '{}'", toml_path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), overrides, toml_path);
}

std::string to_toml(const Config& c) {
  std::string out, section;
  for (const auto& k : schema()) {
    auto dot = k.key.rfind('.');
    std::string sec = k.key.substr(0, dot);
    if (sec != section) {
      out += (out.empty() ? "[" : "\n[") + sec + "]\n";
      section = sec;
    }
    out += k.key.substr(dot + 1) + " = " + k.print(c) + "\n";
  }
  return out;
}

std::vector<std::string> differing_keys(const Config& a, const Config& b) {
  std::vector<std::string> out;
  for (const auto& k : schema())
    if (k.print(a) != k.print(b)) out.push_back(fmt::format("{} = {} (not {})", k.key, k.print(b), k.print(a)));
  return out;
}

std::vector<ConfigKeyDoc> config_key_docs() {
  Config defaults;
  std::vector<ConfigKeyDoc> docs;
  for (const auto& k : schema()) docs.push_back({k.key, k.type, k.print(defaults), k.units, k.allowed, k.meaning});
  return docs;
}

void validate_step_resolves(const Config& c, double d_min, double fastest, const std::string& what) {
  const double m_min = d_min * d_min * d_min;  // mass of the smallest grain (m = d³ in reduced units)
  // The shortest contact: the two smallest grains (m_eff = m_min/2), or the smallest grain on a wall.
  const double tc_gg = contact_duration(c.grain_grain, m_min / 2), tc_gw = contact_duration(c.grain_wall, m_min);
  const double tc = std::min(tc_gg, tc_gw);
  if (c.dt > tc / 20)
    throw ConfigError(fmt::format(
        "config key 'integration.dt' = {} is too large for {}: the shortest contact ({}, grains of diameter {} D) "
        "lasts t_c = {:.4g} sqrt(D/g), and dt must be at most t_c/20 = {:.4g}",
        c.dt, what, tc_gg < tc_gw ? "grain-grain" : "grain-wall", d_min, tc, tc / 20));
  const double k_n = std::min(c.grain_grain.stiffness_normal, c.grain_wall.stiffness_normal);
  const double fastest_allowed = 0.1 * d_min / (2 * std::sqrt(m_min / 2 / k_n));
  if (!(fastest <= fastest_allowed))
    throw ConfigError(fmt::format(
        "{}: a grain moves at {:.4g} sqrt(gD): two grains of diameter {} D meeting head-on at that speed would "
        "overlap by more than a tenth of their diameter (k_n = {} mg/D); at most {:.4g} sqrt(gD) is allowed",
        what, fastest, d_min, k_n, fastest_allowed));
}

namespace {

//! The step resolves the shortest contact and the fastest start, and the cell holds a neighbour
//! search and the grains.
void validate_scales(const Config& c) {
  const double d_max = 1 + c.polydispersity, d_min = 1 - c.polydispersity;
  if (c.initial != InitialKind::file)
    validate_step_resolves(c, d_min, std::abs(c.stream_velocity) + std::sqrt(3.0) * c.drop_velocity,
                           "the dropped grains");
  else  // the grain file's own diameters and speeds are checked when it is read
    validate_step_resolves(c, d_min, 0, "the grains of the config's polydispersity");
  const double cutoff = d_max + c.skin;
  if (c.length < 3 * cutoff)
    throw ConfigError(fmt::format("config key 'geometry.length' = {} is too small: the period must be at least "
                                  "3 (D(1+p) + skin) = {}", c.length, 3 * cutoff));
  if (!c.side_walls && c.width < 3 * cutoff)
    throw ConfigError(fmt::format("config key 'geometry.width' = {} is too small: a periodic width must be at least "
                                  "3 (D(1+p) + skin) = {}", c.width, 3 * cutoff));
  if (c.side_walls && c.width < 2 * d_max)
    throw ConfigError(fmt::format("config key 'geometry.width' = {} is too small: it must hold the largest grain, "
                                  "2 D(1+p) = {}", c.width, 2 * d_max));
  if (c.initial != InitialKind::file && c.drop_height < 0.5 * d_max + c.drop_jitter)
    throw ConfigError(fmt::format("config key 'initial.drop_height' = {} is too small: the lowest grains would touch the "
                                  "base; it must be at least D(1+p)/2 + initial.drop_jitter = {}",
                                  c.drop_height, 0.5 * d_max + c.drop_jitter));
}

//! Every interval of output and averaging is a whole number of steps, each a multiple of the one it samples.
void validate_intervals(const Config& c) {
  c.total_steps();
  const auto series = c.steps_per(c.series_every, "output.series_every");
  if (c.averaging.sample_every > 0) {
    const auto sample = c.steps_per(c.averaging.sample_every, "averaging.sample_every");
    if (sample % series != 0)
      throw ConfigError(fmt::format("config key 'averaging.sample_every' = {} is not allowed: it must be a multiple "
                                    "of output.series_every = {}", c.averaging.sample_every, c.series_every));
    if (c.steps_per(c.averaging.block, "averaging.block") % sample != 0)
      throw ConfigError(fmt::format("config key 'averaging.block' = {} is not allowed: it must be a multiple of "
                                    "averaging.sample_every = {}", c.averaging.block, c.averaging.sample_every));
    const double blocks = c.averaging.window / c.averaging.block;
    if (std::abs(blocks - std::round(blocks)) > 1e-9 * blocks || std::round(blocks) < 3)
      throw ConfigError(fmt::format("config key 'averaging.window' = {} is not allowed: it must be a whole number, at "
                                    "least 3, of averaging.block = {} (the blocks give the error bars)",
                                    c.averaging.window, c.averaging.block));
  }
  auto snap = c.steps_per(c.snapshot_every, "output.snapshot_every");
  auto ckpt = c.steps_per(c.checkpoint_every, "output.checkpoint_every");
  if (ckpt % snap != 0)
    throw ConfigError(fmt::format("config key 'output.checkpoint_every' = {} is not allowed: it must be a multiple "
                                  "of output.snapshot_every = {}", c.checkpoint_every, c.snapshot_every));
}

}  // namespace

void validate(const Config& c) {
  validate_scales(c);
  if (c.initial == InitialKind::file && c.initial_file.empty())
    throw ConfigError("config key 'initial.file' is empty: it is required when initial.kind = \"file\"");
  validate_intervals(c);
  if (c.stop_when_averaged && !(c.averaging.sample_every > 0))
    throw ConfigError("config key 'run.stop_when_averaged' = true needs averaging.sample_every > 0 (no averages, "
                      "nothing to wait for)");
}

}  // namespace flatchute
