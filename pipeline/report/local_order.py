#!/usr/bin/python3
"""make local-order RUNS="DIR ...": the local order (flatchute-bond-order) of runs' snapshots, one table.

Snapshots are not committed; each one read here must be one the committed run logged: its SHA-256
among the outputs of the run's `simulate` events in data/results/PRESET/RUN/events.jsonl (a run
simulated again by `make campaign RERUN=RUN` from its committed config and seed gives the same bytes).
The table names every snapshot by that hash, so whoever replays the run can check each row.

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
           ("interior_crystal_fraction", "1")]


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


def order_rows(binary, run_dir, results, last, criteria):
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
    return [{"preset": preset, "run": name, "snapshot": os.path.relpath(f, run_dir), "sha256": d, **r}
            for f, d, r in zip(files, digests, table)]


def tool_commit(binary):
    """The code_commit and code_dirty lines of flatchute-bond-order's --version, as one."""
    version = subprocess.run([binary, "--version"], capture_output=True, text=True, check=True).stdout
    return "; ".join(line for line in version.splitlines() if line.startswith(("code_commit", "code_dirty")))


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
    rows = [row for r in args.runs for row in order_rows(binary, r, args.results, args.last, args.criteria.split())]
    tmp = args.out + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=[c for c, _ in COLUMNS], extrasaction="ignore")
        w.writeheader()
        f.write("# format: flatchute-local-order v1 (the local order of committed runs' snapshots)\n"
                f"# {tool_commit(binary)}\n"
                f"# made by: python3 -m pipeline.report.local_order {' '.join(sys.argv[1:])}\n"
                "# criteria: flatchute-bond-order's defaults" + (f" with {args.criteria}" if args.criteria else "")
                + " (docs/analysis.md, \"Local order\"); each snapshot by its SHA-256, as its run's events.jsonl logs it\n"
                "# units:" + "".join(f" {c} [{u}];" for c, u in COLUMNS) + "\n")
        w.writerows(rows)
    os.replace(tmp, args.out)
    print(f"{args.out}: {len(rows)} snapshots of {len(args.runs)} runs")


if __name__ == "__main__":
    main()
