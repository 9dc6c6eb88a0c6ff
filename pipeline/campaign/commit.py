"""make campaign-commit: finished runs' results to data/results/PRESET/, unfinished runs' progress to
data/campaign/PRESET/, each group's fits once its runs are done, the figures and the check once all are."""
import contextlib
import datetime
import gzip
import json
import math
import os
import re
import shutil
import subprocess
import sys

from pipeline import ROOT
from pipeline.campaign.preset import RERUN_MARK, Preset, last_time
from pipeline.campaign.segment import analyse_finished
from pipeline.provenance import committed


# No committed file is larger than this: a table over it goes in as NAME.gz (gzip without a timestamp:
# the same bytes on a rerun), which paper_figures/common.py reads as it reads NAME (an H̃ = 20 run's (y, z)
# map is 3.4 MB); averages over it even in single precision stay out (commit_grids).
LARGEST_COMMITTED_FILE = 2 * 1024 * 1024


@contextlib.contextmanager
def staged(target):
    """A committed directory written whole or not at all: into TARGET.partial, then swapped in. A commit
    killed half-way leaves TARGET as it was (a run's results are then not there yet, or there whole:
    make figures never reads half a run), and the next commit starts its TARGET.partial afresh."""
    partial, old = target + ".partial", target + ".old"
    shutil.rmtree(partial, ignore_errors=True)
    os.makedirs(partial)
    yield partial
    shutil.rmtree(old, ignore_errors=True)
    if os.path.exists(target):
        os.rename(target, old)
    os.rename(partial, target)
    shutil.rmtree(old, ignore_errors=True)


def copy_files(source, target, names):
    os.makedirs(target, exist_ok=True)
    for name in names:
        path = os.path.join(source, name)
        if not os.path.exists(path):
            continue
        if name.endswith(".csv") and os.path.getsize(path) > LARGEST_COMMITTED_FILE:
            with open(path, "rb") as f, gzip.GzipFile(os.path.join(target, name + ".gz"), "wb", mtime=0) as z:
                shutil.copyfileobj(f, z)
            if os.path.exists(os.path.join(target, name)):
                os.remove(os.path.join(target, name))
        else:
            shutil.copy2(path, os.path.join(target, name))


# The grids a run's tables are computed from: its online averages, and a stopped run's window.h5 (the
# sums of its pile's snapshots, which are not committed: flatchute-analyze reads it in their place).
GRID_FILES = ("averages.h5", "window.h5")


def commit_grids(source, target):
    """TARGET/NAME (NAME: averages.h5 or window.h5), its grids in single precision; when that is still
    over LARGEST_COMMITTED_FILE (its grids' mantissas are noise, which no lossless filter shrinks: an
    H̃ = 20 run's five blocks are 3.2 MB), TARGET/NAME.txt (averages.txt) in its place, saying why and how
    to get it."""
    from pipeline.provenance.single_precision import write_single_precision  # h5py: only here (make campaign-commit installs it)
    name = os.path.basename(source)
    copy, note = os.path.join(target, name), os.path.join(target, name.replace(".h5", ".txt"))
    write_single_precision(source, copy)
    size = os.path.getsize(copy)
    if size <= LARGEST_COMMITTED_FILE:
        if os.path.exists(note):
            os.remove(note)
        return
    os.remove(copy)
    with open(note, "w") as f:
        f.write(f"{name} is not committed: its single-precision copy is {size} bytes, over the "
                f"{LARGEST_COMMITTED_FILE} bytes a committed file may have. The tables beside this file were computed "
                "from the run's full-precision averages; rerunning the run (make campaign, same config and seed) "
                "writes them again, the same bytes.\n")


def cmd_commit(args):
    preset = Preset(args)
    analyse_finished(preset)
    events = [json.loads(l) for l in open(preset.events)] if os.path.exists(preset.events) else []
    for run in preset.runs:
        run_dir, results = preset.run_dir(run), os.path.join(preset.results, run)
        finished = os.path.exists(os.path.join(preset.sim_dir, f"{run}.done")) and \
            os.path.exists(os.path.join(results, "summary.csv"))
        if finished:
            target = os.path.join(preset.committed_results, run)
            mine = run_events(events, run, [os.path.join(target, "events.jsonl"),
                                            os.path.join(preset.committed_progress, run, "events.jsonl")],
                              since=preset.rerun_since(run))
            if event_keys(mine) == event_keys(run_events([], run, [os.path.join(target, "events.jsonl")])):
                # Nothing this work folder did that the committed run lacks: left as committed (it may
                # have been analysed again since, elsewhere, or replayed: a commit from here would undo
                # the one and drop the other's record).
                continue
            with staged(target) as partial:
                copy_files(results, partial, sorted(set(os.listdir(results)) - set(GRID_FILES)))
                copy_files(run_dir, partial, ["series.csv", "config.toml", "finished.txt"])
                sources = [p for p in (os.path.join(run_dir, "averages.h5"), os.path.join(results, "window.h5"))
                           if os.path.exists(p)]
                for source in sources:
                    commit_grids(source, partial)
                write_events(mine, os.path.join(partial, "events.jsonl"))
                write_cost(run_dir, mine, os.path.join(partial, "cost.csv"))
            made = [os.path.join(target, f) for f in (*GRID_FILES, "averages.txt", "window.txt", "cost.csv")
                    if os.path.exists(os.path.join(target, f))]
            committed.record_event(preset.committed_results, f"commit:{run}", made,
                                   inputs={source: committed.sha256(source) for source in sources},
                                   note="python3 -m pipeline.campaign commit: averages.h5 (and a stopped run's window.h5) "
                                        "with its grids in single precision (single_precision.py), cost.csv from the last "
                                        "checkpoint and the events")
            shutil.rmtree(os.path.join(preset.committed_progress, run), ignore_errors=True)
            print(f"{run}: results in {os.path.relpath(target, ROOT)}")
        elif os.path.exists(os.path.join(run_dir, "checkpoint.h5")) and not preset.done(run):
            progress = os.path.join(preset.committed_progress, run)
            mine = run_events(events, run, [os.path.join(progress, "events.jsonl")], since=preset.rerun_since(run))
            with staged(progress) as partial:
                copy_files(run_dir, partial, ["checkpoint.h5", "series.csv", "averages.h5", "config.toml", RERUN_MARK])
                write_events(mine, os.path.join(partial, "events.jsonl"))
            print(f"{run}: progress (t = {last_time(os.path.join(run_dir, 'series.csv')):g}) in "
                  f"{os.path.relpath(os.path.join(preset.committed_progress, run), ROOT)}")
    commit_fits(preset)
    commit_final(preset)


def run_events(events, run, committed, since=None):
    """The run's events: those committed before (in the files `committed`: segments run on other
    machines) and this machine's log's, each once, in the order they started; of a rerun (`since`: when
    it started), only those from then on."""
    seen, kept = set(), []
    for e in [json.loads(l) for path in committed if os.path.exists(path) for l in open(path)] + events:
        key = (e["step"], e.get("start"))
        if since is not None and (not e.get("start") or datetime.datetime.fromisoformat(e["start"]) < since):
            continue
        if e["step"] in (f"simulate:{run}", f"analyse:{run}") and key not in seen:
            seen.add(key), kept.append(e)
    return sorted(kept, key=lambda e: e.get("start") or "")


def event_keys(events):
    return [(e["step"], e.get("start")) for e in events]


def write_events(events, path):
    with open(path + ".tmp", "w") as f:
        for e in events:
            f.write(json.dumps(e) + "\n")
    os.replace(path + ".tmp", path)


def segment_threads(event):
    """How many threads a simulation segment of the event log ran on (its command's --threads)."""
    command = event.get("command", [])
    return int(command[command.index("--threads") + 1]) if "--threads" in command else 1


def write_cost(run_dir, events, path):
    """What the run cost: its grains, steps and particle-steps, and the wall-clock seconds of its
    simulation segments (from the event log, whichever machines they ran on), those times their
    threads, and the CPU seconds the segments used (nan when a segment was logged before step.py
    recorded them)."""
    import h5py
    with h5py.File(os.path.join(run_dir, "checkpoint.h5"), "r") as f:  # the last one: the run's end
        grains, steps = int(f.attrs["mobile_count"]), int(f.attrs["step"])
    with open(os.path.join(run_dir, "finished.txt")) as f:
        time_end = float(re.search(r"t = ([0-9.e+-]+)", f.read()).group(1))
    simulated = [e for e in events if e["step"].startswith("simulate:") and e.get("end")]
    segments = [((datetime.datetime.fromisoformat(e["end"]) - datetime.datetime.fromisoformat(e["start"])).total_seconds(),
                 segment_threads(e)) for e in simulated]
    seconds, core_seconds = sum(s for s, _ in segments), sum(s * n for s, n in segments)
    cpu_seconds = sum(e.get("cpu_seconds", math.nan) for e in simulated)
    with open(path, "w") as f:
        f.write("grains,steps,simulated_time,particle_steps,wall_seconds,particle_steps_per_second,core_seconds,"
                "cpu_seconds\n"
                "# units: simulated_time sqrt(D/g); wall_seconds of the simulation segments (on cores shared with "
                "other work), core_seconds the same times their threads, cpu_seconds what their threads used "
                "(user + system: a pause costs none)\n")
        f.write(f"{grains},{steps},{time_end:g},{grains * steps},{seconds:.0f},{grains * steps / max(seconds, 1e-9):.4g},"
                f"{core_seconds:.0f},{cpu_seconds:.0f}\n")


def make_committed(preset):
    """make, drawing from the committed results (data/results/PRESET) as on any machine: nothing is
    simulated or analysed again."""
    return ["make", "--no-print-directory", f"PRESET={preset.name}", f"BUILD={preset.build}", f"WORK={preset.work}",
            f"RES_DIR={preset.committed_results}", "COMMITTED=1", "PROGRAMS=pinned"]


def commit_fits(preset):
    """Each group's fits once every run of the group is committed (data/results/PRESET/fits-GROUP/), from
    the committed results (a run being simulated again by its old ones until its rerun is committed):
    the check's fitted rows need only their group, not the whole campaign. A group that is not a sweep in
    θ (`fitted = false` in the preset) has none."""
    for group in preset.fitted_groups:
        if not all(preset.committed(r) for r in preset.group_runs[group]):
            continue
        fits = os.path.join(preset.results, f"fits-{group}")
        if subprocess.run(make_committed(preset) + [os.path.join(fits, "fits.csv")], cwd=ROOT).returncode != 0:
            sys.exit(f"error: the fits of group {group} failed")
        target = os.path.join(preset.committed_results, f"fits-{group}")
        with staged(target) as partial:
            copy_files(fits, partial, sorted(os.listdir(fits)))
        summaries = [os.path.join(preset.committed_results, r, "summary.csv") for r in preset.group_runs[group]]
        committed.record_event(preset.committed_results, f"commit:fits-{group}",
                               [os.path.join(target, f) for f in sorted(os.listdir(target))],
                               inputs={os.path.relpath(p, preset.committed_results): committed.sha256(p) for p in summaries},
                               note="make fits from the committed results (flatchute-fit)")
        print(f"fits-{group}: in {os.path.relpath(preset.committed_results, ROOT)}/fits-{group}")


def commit_final(preset):
    """Once every run is committed: the figures (PNG, data/results/PRESET/figures/) and the published-number
    check (data/results/PRESET/check-published.md), drawn from the committed results as `make figures`
    and `make check-published` draw them on any machine (so that they always agree with them, reruns in
    flight or not)."""
    if not all(preset.committed(r) for r in preset.runs):
        return
    drawn = make_committed(preset)
    if subprocess.run(drawn + ["figures"], cwd=ROOT).returncode != 0:
        sys.exit("error: the figures could not be drawn from the committed results")
    figures = os.path.join(preset.work, "figures", preset.name)
    with staged(os.path.join(preset.committed_results, "figures")) as target:
        copy_files(figures, target, sorted(f for f in os.listdir(figures) if f.endswith(".png")))
        with open(os.path.join(target, "README.md"), "w") as f:  # in place of figures-so-far's, which names fewer runs
            f.write(f"# The {preset.name} preset's figures\n\nFrom all {len(preset.runs)} runs, drawn by `make campaign-commit "
                    f"PRESET={preset.name}` as `make figures PRESET={preset.name}` draws them from the committed results "
                    f"(data/results/{preset.name}/), each group's fits from all its runs.\n")
    subprocess.run(drawn + ["check-published"], cwd=ROOT)  # exits 1 when a row fails: the table says which
    results = preset.committed_results
    summaries = {os.path.relpath(p, results): committed.sha256(p)
                 for p in (os.path.join(results, r, "summary.csv") for r in preset.runs) if os.path.exists(p)}
    figures_dir = os.path.join(results, "figures")
    committed.record_event(results, "commit:figures", [os.path.join(figures_dir, f) for f in sorted(os.listdir(figures_dir))],
                           inputs=summaries, note="make figures from the committed results")
    table = os.path.join(results, "check-published.md")
    if os.path.exists(table):
        committed.record_event(results, "commit:check-published", [table], inputs=summaries,
                               note="make check-published from the committed results")
    print(f"figures and check-published.md: in {preset.committed_results}")
