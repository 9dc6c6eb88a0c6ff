// flatchute-sim: the DEM engine's command line.
#include <csignal>
#include <signal.h>  // sigprocmask
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include "app/run.hpp"
#include "core/config.hpp"
#include "io/hdf5_file.hpp"
#include "io/provenance.hpp"
#include "io/command_line.hpp"

namespace {
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void request_stop(int signal) { stop_signal = signal; }

// A stop asked at any moment, even before the run starts, is a checkpointed stop, never a kill: the
// handlers go in first, then the signals are unblocked (pipeline/provenance/step.py starts us with them blocked,
// so that one sent while we load is held until here).
// SIGHUP (a closed terminal or ssh session) stops the run the same way: a checkpoint, not a loss.
void catch_stop_signals() {
  sigset_t stops;
  sigemptyset(&stops);
  for (int s : {SIGTERM, SIGINT, SIGHUP}) {
    std::signal(s, request_stop);
    sigaddset(&stops, s);
  }
  sigprocmask(SIG_UNBLOCK, &stops, nullptr);
}
//! docs/config.md's table: every key with its default, units and allowed values.
void print_config_docs() {
  fmt::print("| key | default | units | allowed | meaning |\n|---|---|---|---|---|\n");
  for (const auto& k : flatchute::config_key_docs())
    fmt::print("| `{}` | `{}` | {} | {} | {} |\n", k.key, k.default_value, k.units.empty() ? "–" : k.units,
               k.allowed, k.meaning);
}

//! What the command line asks for.
struct Arguments {
  std::string config_path, out_dir;
  std::vector<std::string> overrides;
  flatchute::RunOptions options;
  int threads = 0;
  bool quiet = false, print_config = false, config_docs = false;
};

//! The options, each with its help line, bound to `a`.
void declare_options(CLI::App& app, Arguments& a) {
  app.add_option("--config", a.config_path, "TOML run description (default: the paper's defaults)");
  app.add_option("--set", a.overrides, "override one key, e.g. --set geometry.angle_deg=21 (repeatable)");
  app.add_option("--out", a.out_dir, "run directory (created; must not hold a run unless --resume)");
  app.add_flag("--resume", a.options.resume, "continue the run in --out from its latest checkpoint");
  app.add_option("--threads", a.threads, "OpenMP threads (default: OMP_NUM_THREADS); results do not depend on it")
      ->check(CLI::PositiveNumber);
  app.add_flag("--quiet", a.quiet, "no progress lines on stderr");
  app.add_option("--progress-every", a.options.progress_every, "seconds between two progress lines (default 5)")
      ->check(CLI::PositiveNumber);
  app.add_option("--label", a.options.label, "put [LABEL] before each progress line (runs side by side)");
  app.add_flag("--profile", a.options.profile,
               "print the time split (neighbour build, contacts, walls, integration, output) and each thread's work");
  app.add_flag("--serial-reference", a.options.serial_reference,
               "step by the plain serial path (one thread, every listed pair through the contact law): the same "
               "bytes as the threaded step, several times slower; for checking it");
  app.add_flag("--print-config", a.print_config, "print the resolved configuration as TOML and exit");
  app.set_version_flag("--version", flatchute::build_info(),
                       "print the code version, build flags, compiler and library versions");
  app.add_flag("--config-docs", a.config_docs, "print every config key with default, units and allowed values (Markdown)");
  app.add_option("--stop-after-step", a.options.stop_after_step, "stop at this step as if killed (restart tests)")
      ->group("");
}

//! Does what `a` asks; returns the exit status (2: a bad config or command line, 3: the run directory
//! is in use by another flatchute-sim, 1: a failed run).
int run(Arguments& a) {
  using namespace flatchute;
  try {
    Config c = a.config_path.empty() ? parse_config("", a.overrides, "<defaults>") : load_config(a.config_path, a.overrides);
    if (a.print_config) {
      fmt::print("{}", to_toml(c));
      return 0;
    }
    if (a.out_dir.empty()) {
      fmt::print(stderr, "error: --out DIR is required (see --help)\n");
      return 2;
    }
    if (a.threads > 0) omp_set_num_threads(a.threads);
    a.options.progress = !a.quiet;
    a.options.stop_requested = &stop_signal;
    run_simulation(c, a.out_dir, a.options);
  } catch (const RunInUse& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 3;
  } catch (const ConfigError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  catch_stop_signals();
  CLI::App app{
      "flatchute-sim: DEM simulation of a granular flow down a flat frictional channel (Brodu, Richard & Delannay).\n"
      "Reduced units: D (mean diameter), m (mass of a grain of diameter D), g; time in sqrt(D/g).\n"
      "Writes DIR/config.toml, DIR/series.csv, DIR/snapshots/snap_NNNNNN.h5 (+ snapshots.xdmf for ParaView)\n"
      "and DIR/checkpoint.h5 (and DIR/averages.h5 with [averaging]). Every config key is listed in docs/config.md\n"
      "(or --config-docs). On SIGTERM, SIGINT or SIGHUP the run finishes its stretch of steps (at most 1,000), writes a\n"
      "checkpoint and exits 0: --resume continues it, to the same bytes as a run that never stopped.\n"
      "Exit status: 0 done or stopped on a signal, 1 the run failed (a message says why; the last checkpoint is\n"
      "kept), 2 a bad config, grain file or command line (nothing written), 3 DIR is another flatchute-sim's.\n"
      "Example: flatchute-sim --config data/presets/channel.toml --set geometry.angle_deg=21 --out runs/a21"};
  Arguments a;
  declare_options(app, a);
  if (const auto status = flatchute::parse_command_line(app, argc, argv)) return *status;
  if (a.config_docs) {
    print_config_docs();
    return 0;
  }
  return run(a);
}
