"""make campaign / campaign-status / campaign-commit: a preset's simulations in resumable segments.

    python3 -m pipeline.campaign run    --preset paper --hours H [--jobs 2]          (this machine)
    python3 -m pipeline.campaign run    --preset paper --scheduler slurm [--time 04:00:00] [--partition P] [--account A]
    python3 -m pipeline.campaign status --preset paper [--scheduler slurm]
    python3 -m pipeline.campaign commit --preset paper

`run` restores the committed progress (data/campaign/PRESET/NAME/: checkpoint, series, averages) of every
unfinished run into WORK/runs/PRESET/, then simulates what is not done, one segment at a time per run,
each on one thread (the last runs on the free cores' too) through the event log (pipeline/provenance/step.py). A
segment ends when its run is finished or when it is sent SIGTERM: the simulation finishes its stretch
of steps, writes a checkpoint and exits, and the next segment resumes it to the same bytes.
- on this machine, `--jobs` runs at a time until the deadline (H hours from now), when every running
  segment is sent SIGTERM; every `--progress-every` seconds a line per running simulation. Once no
  run waits, a slot that a finished run frees goes to a run still going: stopped at its next step,
  it resumes on more threads (the same bytes);
- with Slurm, one batch job per run (`sbatch`, one CPU, `--time`), signalled `--grace` seconds before
  its wall-time (`--signal=B:TERM@grace`); a job whose run is not finished submits the next one.
  `run --wait` stays until the queue holds none of the preset's jobs.
A simulation that writes nothing and uses no CPU for `--silent` seconds (hung: docs/reliability.md) is
killed by its segment's watchdog and resumed from its last checkpoint, at most three times a run here.
A run that finishes is analysed by the next `run`, `status` or `commit` (on this machine: at once).
`commit` copies, for each finished run, its analysis tables (one over 2 MiB gzipped, as NAME.csv.gz), averages.h5 (its grids in single precision:
pipeline/provenance/single_precision.py; left out, with averages.txt saying why, when even that is over 2 MiB), series.csv and event-log lines to data/results/PRESET/NAME/, and for each unfinished one its checkpoint, series and averages to
data/campaign/PRESET/NAME/ (removed once the run is finished): `git add data/` and commit.
`run --rerun NAME,...` simulates committed runs again from t = 0 (their directory in WORK made afresh and
marked, WORK/runs/PRESET/NAME/rerun.txt): `commit` then replaces each committed run whole, with only the
events since its rerun started (the old run stays in git), and carries the mark with its progress.
`status` prints each run's state, simulated time and the hours left at its measured speed (a running
run's at its speed now; with Slurm, the job's state in the queue too).

The modules beside this one: preset (a preset's runs and their state on disk), segment (one run's
segment), watchdog (a hung simulation), local (the schedule on this machine), slurm, status, commit, cost (the cost model).
"""
import argparse
import os
import sys

from pipeline import ROOT
from pipeline.campaign.commit import cmd_commit
from pipeline.campaign.local import run_here
from pipeline.campaign.preset import Preset, restore, selected_runs, start_reruns
from pipeline.campaign.segment import cmd_segment
from pipeline.campaign.slurm import run_on_slurm
from pipeline.campaign.status import cmd_status
from pipeline.campaign.watchdog import SILENT


def cmd_run(args):
    preset = Preset(args)
    os.makedirs(preset.sim_dir, exist_ok=True)
    for run in start_reruns(preset, args.rerun):
        print(f"{run}: committed, simulated again from t = 0 (--rerun)", flush=True)
    for run in selected_runs(preset, args.groups):
        if not preset.done(run) and restore(preset, run):
            print(f"{run}: resumed from {os.path.relpath(os.path.join(preset.committed_progress, run), ROOT)}", flush=True)
    if args.scheduler == "slurm":
        run_on_slurm(args, preset)
        failures = []
    else:
        failures = run_here(args, preset)
    cmd_status(args)
    if failures:
        sys.exit(f"error: {len(failures)} segment(s) failed: {', '.join(failures)} (their logs: "
                 f"{os.path.relpath(preset.sim_dir, ROOT)}/NAME.log)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    for name, func in (("run", cmd_run), ("status", cmd_status), ("commit", cmd_commit), ("segment", cmd_segment)):
        p = sub.add_parser(name)
        p.add_argument("--preset", required=True)
        p.add_argument("--build", default=os.path.join(ROOT, "build"), help="where the binaries are (BUILD/bin)")
        p.add_argument("--work", help="where runs, results and logs go (make's WORK; default: --build)")
        p.add_argument("--data", default=os.path.join(ROOT, "data"), help="where results and progress are committed")
        p.add_argument("--jobs", type=int, default=2, help="simulations at once on this machine, one thread each (the last ones share the free slots as threads)")
        p.add_argument("--scheduler", choices=("local", "slurm"), default="local")
        p.set_defaults(func=func)
        if name in ("run", "segment"):
            p.add_argument("--silent", type=float, default=SILENT, help="seconds a simulation may go without "
                           "output or CPU before the watchdog calls it hung, kills it and resumes it (default: %(default)g)")
        if name == "run":
            p.add_argument("--hours", type=float, help="on this machine: stop (resumably) after this many hours")
            p.add_argument("--progress-every", type=float, default=300, help="seconds between progress lines")
            p.add_argument("--time", default="04:00:00", help="Slurm: wall-time of one job (one segment)")
            p.add_argument("--grace", type=int, default=300, help="Slurm: seconds before the wall-time to checkpoint")
            p.add_argument("--partition", help="Slurm: partition (default: the cluster's)")
            p.add_argument("--account", help="Slurm: account to charge")
            p.add_argument("--wait", action="store_true", help="Slurm: stay until the preset's jobs have all left the queue")
            p.add_argument("--groups", help="comma-separated groups: run only theirs (default: every run)")
            p.add_argument("--rerun", help="comma-separated committed runs to simulate again from t = 0 (one made "
                           "from a dirty tree): `commit` then replaces each whole, its old events dropped")
            p.add_argument("--order", choices=("longest", "preset"), default="longest",
                           help="on this machine: longest first by the cost model (make campaign-estimate), or preset order")
            p.add_argument("--segment-time", type=float, help="end each segment (resumably) after this much "
                           "simulated time, sqrt(D/g): shorter jobs, which a busy queue backfills sooner")
        if name == "segment":
            p.add_argument("--run", required=True)
            p.add_argument("--resubmit", help="Slurm: the batch script to submit again when the run is stopped")
            p.add_argument("--length", type=float, help="stop the simulation (resumably) this much simulated time on")
            p.add_argument("--until", type=float, help="stop the simulation (resumably) at this simulated time (a "
                           "segment resumed on more threads)")
            p.add_argument("--threads", type=int, default=1, help="OpenMP threads of the simulation")
    args = ap.parse_args()
    args.func(args)


if __name__ == "__main__":
    main()
