#!/usr/bin/python3
"""make local-order RUNS="DIR ...": the local order (flatchute-bond-order) of runs' snapshots, one table.

Snapshots are not committed; each one read here must be one the committed run logged: its SHA-256
among the outputs of the run's `simulate` events in data/results/PRESET/RUN/events.jsonl (a run
simulated again by `make campaign RERUN=RUN` from its committed config and seed gives the same bytes).
The table names every snapshot by that hash, so whoever replays the run can check each row, and the
commit of the flatchute-bond-order that measured it. An existing table keeps the rows of the runs not
given this time: a run is measured once, while its work folder holds its snapshots.

    local_order.py --build build --out data/results/local-order.csv [--last N] RUN_DIR...
"""
import argparse
import csv
import glob
import os
import subprocess
import sys
import tempfile

from pipeline import ROOT
from pipeline.provenance.committed import logged_hashes, read_events, sha256
from pipeline.results import records

COLUMNS = [("preset", "-"), ("run", "-"), ("snapshot", "-"), ("sha256", "-"), ("time", "sqrt(D/g)"), ("grains", "1"),
           ("neighbours", "1"), ("q6", "1"), ("crystal_fraction", "1"), ("interior_grains", "1"),
           ("interior_crystal_fraction", "1"), ("code_commit", "-")]


def committed_run(run_dir, results):
    """(preset, run, the committed run's directory) of a campaign's run directory WORK/runs/PRESET/RUN, or
    exit saying it is not a committed run's."""
    run_dir = os.path.normpath(os.path.abspath(run_dir))
    name, preset = os.path.basename(run_dir), os.path.basename(os.path.dirname(run_dir))
    committed = os.path.join(results, preset, name)
    if not os.path.isfile(os.path.join(committed, "events.jsonl")):
        sys.exit(f"error: {run_dir}: no committed run {preset}/{name} ({committed}/events.jsonl); "
                 "a run directory is WORK/runs/PRESET/RUN of a committed run")
    return preset, name, committed


def chosen_snapshots(run_dir, last):
    """The run's snapshots in time order (its last `last` only, when not 0), and its pile (a stopped run's
    final state) when it has one."""
    snapshots = sorted(glob.glob(os.path.join(run_dir, "snapshots", "snap_*.h5")))[-last if last else 0:]
    pile = os.path.join(run_dir, "pile.h5")
    return snapshots + ([pile] if os.path.exists(pile) else [])


def order_rows(binary, commit, run_dir, results, last, criteria):
    preset, name, committed = committed_run(run_dir, results)
    logged = logged_hashes([e for e in read_events(os.path.join(committed, "events.jsonl"))
                            if e.get("step", "").startswith("simulate:")], os.path.basename)
    files = chosen_snapshots(run_dir, last)
    if not files:
        sys.exit(f"error: {run_dir}: no snapshots (snapshots/snap_*.h5 or pile.h5) to read")
    digests = [sha256(f) for f in files]
    for f, d in zip(files, digests):
        if d not in logged.get(os.path.basename(f), set()):
            sys.exit(f"error: {f}: its SHA-256 {d[:12]}… is not among the snapshots the committed run "
                     f"{preset}/{name} logged: not that run's output")
    with tempfile.TemporaryDirectory() as scratch:
        out = os.path.join(scratch, "order.csv")
        subprocess.run([binary, *files, "--out", out, *criteria], check=True, stdout=subprocess.DEVNULL)
        table = records(out)
    return [{"preset": preset, "run": name, "snapshot": os.path.relpath(f, run_dir), "sha256": d, **r,
             "code_commit": commit} for f, d, r in zip(files, digests, table)]


def tool_commit(binary):
    """flatchute-bond-order's commit, short, with "-dirty" when it was built from a dirty tree."""
    version = dict(line.split(": ", 1) for line in subprocess.run([binary, "--version"], capture_output=True, text=True,
                                                                  check=True).stdout.splitlines() if ": " in line)
    return version.get("code_commit", "unknown")[:12] + ("-dirty" if version.get("code_dirty") == "true" else "")


def criteria_line(criteria):
    return ("# criteria: flatchute-bond-order's defaults" + (f" with {criteria}" if criteria else "")
            + " (docs/analysis.md, \"Local order\"); each snapshot by its SHA-256, as its run's events.jsonl logs it\n")


def kept_rows(path, measured, criteria):
    """The rows of an existing table at `path` whose runs are not among `measured` ((preset, run) pairs);
    none when it was made with other criteria."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        if criteria_line(criteria) not in f.read():
            print(f"{path}: made with other criteria: its rows are not kept", file=sys.stderr)
            return []
    return [r for r in records(path) if (r["preset"], r["run"]) not in measured]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+", help="run directories (a campaign's WORK/runs/PRESET/RUN) of committed runs")
    p.add_argument("--build", default="build", help="the build whose bin/flatchute-bond-order to run")
    p.add_argument("--out", required=True, help="CSV table to write")
    p.add_argument("--results", default=os.path.join(ROOT, "data", "results"),
                   help="where the committed runs are, PRESET/RUN (default data/results)")
    p.add_argument("--last", type=int, default=0, help="snapshots a run, its last LAST (default 0: all), besides its pile")
    p.add_argument("--criteria", default="", help="options passed to flatchute-bond-order (e.g. '--cutoff 1.3')")
    args = p.parse_args()
    if args.last < 0:
        sys.exit("error: --last must be 0 (every snapshot) or more")
    binary = os.path.join(args.build, "bin", "flatchute-bond-order")
    if not os.access(binary, os.X_OK):
        sys.exit(f"error: {binary} not found: make programs BUILD={args.build}")
    for r in args.runs:
        if not os.path.isfile(os.path.join(r, "config.toml")):
            sys.exit(f"error: {r}: not a run directory (no config.toml)")
    commit = tool_commit(binary)
    new = [row for r in args.runs for row in order_rows(binary, commit, r, args.results, args.last, args.criteria.split())]
    rows = sorted(kept_rows(args.out, {(r["preset"], r["run"]) for r in new}, args.criteria) + new,
                  key=lambda r: (r["preset"], r["run"], float(r["time"])))
    tmp = args.out + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=[c for c, _ in COLUMNS], extrasaction="ignore")
        w.writeheader()
        f.write("# format: flatchute-local-order v1 (the local order of committed runs' snapshots)\n"
                f"# last made by: python3 -m pipeline.report.local_order {' '.join(sys.argv[1:])}\n"
                + criteria_line(args.criteria) +
                "# units:" + "".join(f" {c} [{u}];" for c, u in COLUMNS) + "\n")
        w.writerows(rows)
    os.replace(tmp, args.out)
    print(f"{args.out}: {len(new)} snapshots of {len(args.runs)} runs measured, {len(rows) - len(new)} rows of "
          f"other runs kept")


if __name__ == "__main__":
    main()
