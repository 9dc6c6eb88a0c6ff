"""A preset's runs and what is on disk of each: its directories, its series' last time, whether it
is at rest, its averaging state, its committed progress."""
import csv
import datetime
import os
import shutil
import sys

from pipeline import ROOT
from pipeline.campaign.stop_rule import REST_KINETIC_ENERGY
from pipeline.results import records


PY = "/usr/bin/python3"


class Preset:
    def __init__(self, args):
        name, self.name, self.build = args.preset, args.preset, os.path.abspath(args.build)
        self.work = os.path.abspath(args.work or args.build)
        self.runs_dir = os.path.join(ROOT, "data", "runs", name)
        manifest = os.path.join(self.runs_dir, "manifest.csv")
        if not os.path.exists(manifest):
            sys.exit(f"error: {manifest} is missing: `make runs PRESET={name}` writes it")
        rows = records(manifest)
        self.runs = [r["name"] for r in rows]
        self.groups = sorted({r["group"] for r in rows})
        self.group_runs = {g: [r["name"] for r in rows if r["group"] == g] for g in self.groups}
        self.fitted_groups = fitted_groups(os.path.join(self.runs_dir, "runs.mk"))
        self.sim_dir = os.path.join(self.work, "runs", name)
        self.results = os.path.join(self.work, "results", name)
        self.committed_results = os.path.join(args.data, "results", name)
        self.committed_progress = os.path.join(args.data, "campaign", name)
        self.events = os.path.join(self.work, f"events-{name}.jsonl")
        self.speeds = os.path.join(self.work, f"campaign-{name}.jsonl")

    def run_dir(self, run):
        return os.path.join(self.sim_dir, run)

    def done(self, run):
        return os.path.exists(os.path.join(self.sim_dir, f"{run}.done")) or \
            (self.committed(run) and self.rerun_since(run) is None)

    def committed(self, run):
        """Whether the run has committed results (a committed run being simulated again keeps its old
        ones until the rerun is committed in their place)."""
        return os.path.exists(os.path.join(self.committed_results, run, "summary.csv"))

    def rerun_since(self, run):
        """When the run's rerun started (a datetime), or None when the run is not being run again: the
        mark in its directory, or in its committed progress (a rerun continued on another machine)."""
        for place in (self.run_dir(run), os.path.join(self.committed_progress, run)):
            path = os.path.join(place, RERUN_MARK)
            if os.path.exists(path):
                with open(path) as f:
                    return datetime.datetime.fromisoformat(f.readline().strip())
        return None


def fitted_groups(runs_mk):
    """The groups that are sweeps in θ, which get fits (runs.mk's PRESET_FITTED: pipeline/make_runs.py)."""
    with open(runs_mk) as f:
        for line in f:
            if line.startswith("PRESET_FITTED :="):
                return line.split(":=", 1)[1].split()
    sys.exit(f"error: {runs_mk} has no PRESET_FITTED line: `make runs` writes it again")


# In a run's directory: the run is a committed one simulated again from t = 0 since the time it holds.
RERUN_MARK = "rerun.txt"


def selected_runs(preset, groups):
    """The preset's runs of the comma-separated `groups` (all of them when None), in preset order: a
    campaign whose runs in flight stay on the engine they started with runs the other groups beside
    them from a second build."""
    if not groups:
        return list(preset.runs)
    wanted = groups.split(",")
    unknown = [g for g in wanted if g not in preset.groups]
    if unknown:
        sys.exit(f"error: the {preset.name} preset has no group {', '.join(unknown)}; its groups are: {', '.join(preset.groups)}")
    return [r for r in preset.runs if any(r in preset.group_runs[g] for g in wanted)]


def start_reruns(preset, names):
    """The committed runs `names` (comma-separated) simulated again from t = 0 (a run made from a dirty
    tree, say): each one's directory in the build made afresh and marked with the time its rerun started,
    so that its commit replaces the committed run whole, with the events from then on only. A rerun
    already started (marked) goes on; one already done is not started again."""
    wanted = [n for n in (names or "").split(",") if n]
    unknown = [n for n in wanted if n not in preset.runs]
    if unknown:
        sys.exit(f"error: the {preset.name} preset has no run {', '.join(unknown)} (--rerun takes committed runs of it)")
    absent = [n for n in wanted if not os.path.exists(os.path.join(preset.committed_results, n, "summary.csv"))]
    if absent:
        sys.exit(f"error: --rerun {', '.join(absent)}: not committed in {preset.committed_results}; a run not "
                 "committed yet is simulated by the campaign without --rerun")
    started = []
    for run in wanted:
        if preset.rerun_since(run) is not None:
            continue
        shutil.rmtree(preset.run_dir(run), ignore_errors=True)
        shutil.rmtree(os.path.join(preset.results, run), ignore_errors=True)
        if os.path.exists(os.path.join(preset.sim_dir, f"{run}.done")):
            os.remove(os.path.join(preset.sim_dir, f"{run}.done"))
        os.makedirs(preset.run_dir(run))
        with open(os.path.join(preset.run_dir(run), RERUN_MARK), "w") as f:
            f.write(datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="milliseconds") + "\n"
                    "this committed run is simulated again from t = 0; its commit replaces the committed one, "
                    "with the events from the time above on\n")
        started.append(run)
    return started


def toml_value(path, section, key, default=None):
    import tomllib
    with open(path, "rb") as f:
        return tomllib.load(f).get(section, {}).get(key, default)


def last_time(series):
    """The last row's time of a series.csv (sqrt(D/g)), 0 when it has none."""
    if not os.path.exists(series):
        return 0.0
    with open(series, "rb") as f:
        f.seek(0, 2)
        f.seek(max(0, f.tell() - 4096))
        lines = [l for l in f.read().decode(errors="replace").splitlines() if l and l[0].isdigit()]
    return float(lines[-1].split(",")[1]) if lines else 0.0


def at_rest_since(series):
    """The time (sqrt(D/g)) from which a series.csv's kinetic energy has stayed below
    REST_KINETIC_ENERGY, or None when its last row is above it (or it has no rows)."""
    if not os.path.exists(series):
        return None
    with open(series) as f:
        rows = csv.reader(l for l in f if l[:1].isdigit() or l.startswith("step,"))
        header = next(rows, ["step", "time", "kinetic_energy"])
        time, energy = header.index("time"), header.index("kinetic_energy")
        since = None
        for row in rows:
            if float(row[energy]) >= REST_KINETIC_ENERGY:
                since = None
            elif since is None:
                since = float(row[time])
    return since


def averaging_state(run_dir):
    """(state, window start, closed blocks, started steady) from averages.h5, or the checkpoint's /averaging."""
    try:
        import h5py
    except ImportError:
        return None
    for name, group in (("averages.h5", "/"), ("checkpoint.h5", "/averaging")):
        path = os.path.join(run_dir, name)
        if os.path.exists(path):
            try:
                with h5py.File(path, "r") as f:
                    if group not in f:
                        continue
                    a = f[group].attrs
                    if name == "averages.h5":
                        return a["state"].decode() if isinstance(a["state"], bytes) else str(a["state"]), \
                            float(a["window_start"]), int(a["blocks"]), bool(a["started_steady"])
                    state = a["state"]  # its name (format version 2), its index before
                    state = state.decode() if isinstance(state, bytes) else state if isinstance(state, str) else \
                        ["waiting", "averaging", "complete", "stopped"][int(state)]
                    return state, float(a["window_start"]), int(a["closed_blocks"]), bool(a["started_steady"])
            except OSError:
                continue
    return None


def restore(preset, run):
    """Committed progress of an unfinished run into its build directory (when the build has none)."""
    source, target = os.path.join(preset.committed_progress, run), preset.run_dir(run)
    if not os.path.exists(os.path.join(source, "checkpoint.h5")) or os.path.exists(os.path.join(target, "checkpoint.h5")):
        return False
    os.makedirs(os.path.join(target, "snapshots"), exist_ok=True)
    for name in os.listdir(source):
        shutil.copy2(os.path.join(source, name), os.path.join(target, name))
    return True


def last_progress(preset, run):
    """The simulation's latest progress line in the run's log ("[run] step ... ETA ...")."""
    path = os.path.join(preset.sim_dir, f"{run}.log")
    with open(path, "rb") as f:
        f.seek(0, 2)
        f.seek(max(0, f.tell() - 2048))
        lines = [l for l in f.read().decode(errors="replace").splitlines() if l.startswith(f"[{run}] step")]
    return lines[-1] if lines else f"[{run}] starting"
