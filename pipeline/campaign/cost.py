#!/usr/bin/python3
"""make campaign-estimate PRESET=NAME [CORES=2]: each run's cost and the campaign's makespan, predicted
from the committed campaigns' measured runs (docs/performance.md, "What a campaign costs").

Each run of the preset is matched to its analog among the reference campaigns' committed runs (the paper
and sensitivity campaigns: the same side walls, base, cell, holdup, friction, polydispersity and start if
there is one, then the nearest angle):
- its simulated time is the analog's (capped by the run's own run.duration, or its fixed averaging
  start + window); an analog that stopped is replayed under the current stop rule on its committed
  series (at rest over the rest interval: sim/average/steady_state.hpp);
- its speed is the analog's measured particle-steps per second of one thread (cost.csv's CPU seconds,
  or its core-seconds: pipeline.results.thread_seconds; mostly one thread of a core shared with a second
  run, and a second thread buys the same work), so a dense run goes at a dense run's speed, a flowing
  one at a flowing one's;
- its grains: H̃ L W / (π/6 (1 + p²)), the count the drop makes to within a grain;
- a settled start adds its settling (SETTLING) at the same speed.
The makespan is that of the campaign's schedule on CORES cores (one run a core; once none waits, a freed
core goes to the run with the most left, as a second thread: SECOND_THREAD faster), longest first beside the
preset-order schedule. `--check` predicts every reference run from the others (leave one out), against
its cost.csv; `--measured` each committed run of the preset from the references but itself. Hours are a
thread's (pipeline.results.thread_seconds), predicted and measured.
"""
import argparse
import copy
import math
import os
import sys
import tomllib

from pipeline import ROOT
from pipeline.campaign.preset import last_time
from pipeline.campaign.stop_rule import REST_KINETIC_ENERGY, rest_interval
from pipeline.results import read_summary, read_table, records, thread_seconds

REFERENCE = os.path.join(ROOT, "data", "results", "paper")
#: The committed campaigns the model learns from: the paper campaign, and what the sensitivity campaign
#: measured (its seeds, starts, cells and bases: runs the paper campaign has no analog of).
REFERENCES = (REFERENCE, os.path.join(ROOT, "data", "results", "sensitivity"))
# initial.kind = "settled": the drop settles on a level channel first, at rest after ≈ 35 time units
# (a 6 × 8 D channel: 35.5; docs/model.md), taken as 40 at the run's speed.
SETTLING = 40.0
MATCHED = (("geometry", "side_walls"), ("geometry", "base"), ("geometry", "length"), ("geometry", "width"),
           ("grains", "mass_holdup"), ("contact.grain_grain", "friction"), ("contact.grain_wall", "friction"),
           ("grains", "polydispersity"), ("initial", "kind"))


def table_of(config, dotted):
    section = config
    for part in dotted.split("."):
        section = section.setdefault(part, {})
    return section


def get(config, dotted, key, default=None):
    section = config
    for part in dotted.split("."):
        section = section.get(part, {})
    return section.get(key, default)


class Reference:
    """A committed run: its full config, measured cost, summary and series."""

    def __init__(self, directory):
        self.name = os.path.basename(directory)
        with open(os.path.join(directory, "config.toml"), "rb") as f:
            self.config = tomllib.load(f)
        self.cost = {k: v[0] for k, v in read_table(os.path.join(directory, "cost.csv")).items()}
        self.summary = read_summary(os.path.join(directory, "summary.csv"))
        self.directory = directory

    @property
    def speed(self):
        """Particle-steps per second of one thread (pipeline.results.thread_seconds): its speed beside
        another run."""
        return self.cost["particle_steps"] / thread_seconds(self.cost)

    @property
    def stopped(self):
        return self.summary["regime"][2] == "stopped"

    def stop_time(self):
        """When the run stops under the current stop rule, from its committed series."""
        steady = get(self.config, "averaging", "steady_interval", 200.0)
        series = read_table(os.path.join(self.directory, "series.csv"))
        t, ke, x = series["time"], series["kinetic_energy"], series["mean_distance_x"]
        interval = rest_interval(steady)
        since = None
        for k in range(len(t)):
            if ke[k] >= REST_KINETIC_ENERGY:
                since = None
                continue
            since = k if since is None else since
            if t[k] - t[since] >= interval - 1e-9 and x[k] - x[since] < 0.01:
                return float(t[k])
        return float(t[-1])


def resolved(run_toml, base):
    """A run description's overrides on a reference run's full config."""
    config = copy.deepcopy(base)
    with open(run_toml, "rb") as f:
        overrides = tomllib.load(f)

    def overlay(target, source):
        for key, value in source.items():
            if isinstance(value, dict):
                overlay(target.setdefault(key, {}), value)
            else:
                target[key] = value
    overlay(config, overrides)
    return config


def grains(config):
    p = get(config, "grains", "polydispersity", 0.1)
    volume = math.pi / 6 * (1 + p * p)
    return round(get(config, "grains", "mass_holdup") * get(config, "geometry", "length") * get(config, "geometry", "width") / volume)


def analog(config, references):
    angle = get(config, "geometry", "angle_deg")

    def distance(r):
        mismatches = sum(get(config, s, k) != get(r.config, s, k) for s, k in MATCHED)
        return (mismatches, abs(get(r.config, "geometry", "angle_deg") - angle))
    return min(references, key=distance)


def predict(config, references):
    """(grains, simulated time, particle-steps, hours, analog's name) of one run."""
    ref = analog(config, references)
    n = grains(config)
    t = ref.stop_time() if ref.stopped else ref.cost["simulated_time"]
    start = get(config, "averaging", "start", "steady")
    if isinstance(start, (int, float)) and not isinstance(start, bool):
        t = start + get(config, "averaging", "window", 500.0)
    t = min(t, get(config, "run", "duration"))
    settled = lambda c: get(c, "initial", "kind", "drop") == "settled"
    if settled(config) and not settled(ref.config):
        t += SETTLING  # the settle on a level channel comes first (a settled analog's cost has its own)
    steps = round(t / get(config, "integration", "dt", 1e-4))
    particle_steps = n * steps
    return n, t, particle_steps, particle_steps / ref.speed / 3600, ref.name


# What a second thread gives a run (make bench, docs/performance.md: 1.83 flowing, 1.91 dense): a run a
# freed core goes to (campaign.py's regrow) then goes this much faster.
SECOND_THREAD = 1.8


def makespan(hours, cores):
    """The campaign's schedule, as campaign.py runs it: runs start in the given order, one per core; once
    none waits, a core a finished run frees goes to the run with the most left, which then runs on two
    threads (SECOND_THREAD faster). Returns the hours until the last run ends, longest first and in the
    given order."""
    def schedule(order):
        pending, clock = list(order), 0.0
        running = []  # [hours left at one thread's speed, threads]
        while pending or running:
            while pending and sum(t for _, t in running) < cores:
                running.append([pending.pop(0), 1])
            if not pending:  # freed cores to the runs with the most left
                free = cores - sum(t for _, t in running)
                for run in sorted(running, key=lambda r: -r[0]):
                    if free and run[1] == 1:
                        run[1], free = 2, free - 1
            speed = [SECOND_THREAD if t == 2 else 1.0 for _, t in running]
            step = min(left / v for (left, _), v in zip(running, speed))
            clock += step
            for run, v in zip(running, speed):
                run[0] -= step * v
            running = [r for r in running if r[0] > 1e-12]
        return clock
    return schedule(sorted(hours, reverse=True)), schedule(hours)


def references_of(*directories):
    """The committed runs with a cost.csv of each of `directories` (those that exist), in order."""
    return [Reference(os.path.join(directory, d)) for directory in directories if os.path.isdir(directory)
            for d in sorted(os.listdir(directory)) if os.path.exists(os.path.join(directory, d, "cost.csv"))]


def predictions(preset, references, itself=None):
    """(run, grains, simulated time, particle-steps, run-hours, analog) of every run of the preset; with
    `itself` (a committed campaign's results of the preset), each run predicted from the references but its
    own committed run there."""
    runs_dir = os.path.join(ROOT, "data", "runs", preset)
    names = [r["name"] for r in records(os.path.join(runs_dir, "manifest.csv"))]
    base = references[0].config
    own = (lambda name: os.path.join(os.path.abspath(itself), name)) if itself else (lambda name: None)
    return [(name, *predict(resolved(os.path.join(runs_dir, f"{name}.toml"), base),
                            [r for r in references if os.path.abspath(r.directory) != own(name)]))
            for name in names]


def model_hours_left(preset, runs):
    """{run: run-hours left by the model} for `runs` of a campaign (a Preset), what each has simulated
    already (its series) taken off; {} when there is no committed campaign to go by."""
    references = references_of(*REFERENCES)
    if not references:
        return {}
    predicted = {r[0]: (r[4], r[2]) for r in predictions(preset.name, references)}
    left = {}
    for run in runs:
        hours, t_end = predicted.get(run, (0.0, 1.0))
        done = last_time(os.path.join(preset.run_dir(run), "series.csv")) or \
            last_time(os.path.join(preset.committed_progress, run, "series.csv"))
        left[run] = hours * max(0.0, 1 - done / t_end) if t_end > 0 else hours
    return left


def estimate(preset, references, cores):
    rows = predictions(preset, references)
    print("| run | grains | t_end (sqrt(D/g)) | particle-steps | run-hours | analog |\n|---|---|---|---|---|---|")
    for name, n, t, ps, h, ref in rows:
        print(f"| {name} | {n} | {t:g} | {ps:.3g} | {h:.2f} | {ref} |")
    hours = [r[4] for r in rows]
    longest_first, in_order = makespan(hours, cores)
    print(f"\n{preset}: {len(rows)} runs, {sum(r[3] for r in rows):.3g} particle-steps, {sum(hours):.1f} run-hours; "
          f"makespan on {cores} cores {longest_first:.1f} h longest first ({in_order:.1f} h in preset order)")


def check(references):
    """Leave one out, against their cost.csv (one thread's hours)."""
    print("| run | measured h | predicted h | analog |\n|---|---|---|---|")
    measured = predicted = 0.0
    for r in references:
        others = [o for o in references if o is not r]
        _, _, _, h, ref = predict(r.config, others)
        m = thread_seconds(r.cost) / 3600
        measured, predicted = measured + m, predicted + h
        print(f"| {r.name} | {m:.2f} | {h:.2f} | {ref} |")
    print(f"\nall {len(references)}: measured {measured:.1f} run-hours, predicted {predicted:.1f} "
          f"({100 * (predicted / measured - 1):+.0f} %)")


def same_branch(run_summary, analog):
    """Whether a run ended in its analog's regime and branch: the same regime label and, flowing, a
    kinetic energy within a factor 2 of the analog's (a slow and a fast layered flow are two branches)."""
    label = run_summary["regime"][2]
    if label != analog.summary["regime"][2]:
        return False
    return label == "stopped" or 0.5 < run_summary["kinetic_energy"][0] / analog.summary["kinetic_energy"][0] < 2


def against_measured(preset, references, measured_dir):
    """The preset's predictions against what its own committed runs measured (cost.csv, in one
    thread's hours), all of them and those that ended in their analog's regime and branch (what the model
    can know)."""
    print("| run | measured h | predicted h | predicted / measured | analog | analog's regime and branch |\n"
          "|---|---|---|---|---|---|")
    by_name = {r.name: r for r in references}
    totals = {"all": [0.0, 0.0, 0], "same": [0.0, 0.0, 0]}
    for name, _, _, _, hours, ref in predictions(preset, references, itself=measured_dir):
        path = os.path.join(measured_dir, name, "cost.csv")
        if not os.path.exists(path):
            continue
        measured = thread_seconds(records(path)[0]) / 3600
        same = same_branch(read_summary(os.path.join(measured_dir, name, "summary.csv")), by_name[ref])
        for key in ("all", "same") if same else ("all",):
            totals[key] = [totals[key][0] + measured, totals[key][1] + hours, totals[key][2] + 1]
        print(f"| {name} | {measured:.2f} | {hours:.2f} | {hours / max(measured, 1e-9):.2f} | {ref} | "
              f"{'yes' if same else 'no'} |")
    for key, what in (("all", "the committed runs"), ("same", "those in their analog's regime and branch")):
        measured, predicted, n = totals[key]
        print(f"{'' if key == 'same' else chr(10)}{preset}: {what} ({n}) measured {measured:.1f} run-hours, predicted "
              f"{predicted:.1f} ({100 * (predicted / max(measured, 1e-9) - 1):+.0f} %)")


def committed_cost(preset):
    """(runs, particle-steps, wall seconds, one thread's seconds: pipeline.results.thread_seconds) over
    the committed runs' cost.csv."""
    runs, particle_steps, seconds, threads = 0, 0, 0.0, 0.0
    for run in preset.runs:
        path = os.path.join(preset.committed_results, run, "cost.csv")
        if os.path.exists(path):
            row = records(path)[0]
            runs, particle_steps = runs + 1, particle_steps + int(row["particle_steps"])
            seconds += float(row["wall_seconds"])
            threads += thread_seconds(row)
    return runs, particle_steps, seconds, threads


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", help="the preset to estimate (data/runs/PRESET/)")
    ap.add_argument("--reference", nargs="+", default=list(REFERENCES),
                    help="committed campaigns' results (each run's config.toml, cost.csv, summary.csv, series.csv); "
                         "default: the paper and sensitivity campaigns")
    ap.add_argument("--cores", type=int, default=2, help="cores for the makespan (one run per core)")
    ap.add_argument("--check", action="store_true", help="predict each reference run from the others")
    ap.add_argument("--measured", help="a committed campaign of --preset (data/results/PRESET): each of its runs' "
                    "prediction against its cost.csv")
    args = ap.parse_args()
    references = references_of(*args.reference)
    if not references:
        sys.exit(f"error: {' '.join(args.reference)}: no committed run with a cost.csv")
    if args.check:
        check(references)
    if args.preset:
        estimate(args.preset, references, args.cores)
    if args.preset and args.measured:
        against_measured(args.preset, references, args.measured)


if __name__ == "__main__":
    main()
