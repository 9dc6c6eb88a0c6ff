"""The campaign with Slurm: one batch job a run and segment, which submits the next one."""
import os
import shlex
import shutil
import subprocess
import sys
import time

from pipeline import ROOT
from pipeline.campaign.preset import selected_runs
from pipeline.campaign.segment import analyse_finished, segment_command


SBATCH = """#!/bin/bash
#SBATCH --job-name={job}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time={time}
#SBATCH --signal=B:TERM@{grace}
#SBATCH --output={log}
#SBATCH --open-mode=append
{extra}# One segment of the flatchute run {run} (written by `python3 -m pipeline.campaign run`): SIGTERM {grace} s before the
# wall-time makes the simulation checkpoint and stop; this job then submits this script again.
cd {root}
exec {command}
"""


def job_name(preset, run):
    return f"flatchute-{preset.name}-{run}"


def slurm_queue(preset):
    """{run: 'STATE job ID, elapsed E, left L'} for the preset's jobs in the Slurm queue."""
    out = subprocess.run(["squeue", "--noheader", "--format=%i|%j|%T|%M|%L"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"error: squeue failed: {out.stderr.strip()}")
    queue, prefix = {}, f"flatchute-{preset.name}-"
    for line in out.stdout.splitlines():
        job, name, state, elapsed, left = line.strip().split("|")
        if name.startswith(prefix):
            queue[name[len(prefix):]] = f"{state.lower()} as job {job}, {elapsed} of it, {left} left"
    return queue


def run_on_slurm(args, preset):
    if shutil.which("sbatch") is None:
        sys.exit("error: SCHEDULER=slurm needs sbatch and squeue on PATH (Debian: slurm-client)")
    analyse_finished(preset)
    queued = slurm_queue(preset)
    scripts = os.path.join(preset.work, "slurm", preset.name)
    os.makedirs(scripts, exist_ok=True)
    extra = "".join(f"#SBATCH --{key}={value}\n" for key, value in
                    (("partition", args.partition), ("account", args.account)) if value)
    for run in selected_runs(preset, args.groups):
        if preset.done(run) or run in queued:
            continue
        script = os.path.join(scripts, f"{run}.sbatch")
        with open(script, "w") as f:
            f.write(SBATCH.format(job=job_name(preset, run), time=args.time, grace=args.grace, extra=extra, run=run,
                                  log=os.path.join(preset.sim_dir, f"{run}.slurm.log"), root=shlex.quote(ROOT),
                                  command=shlex.join(segment_command(args, run, resubmit=script))))
        job = subprocess.run(["sbatch", "--parsable", script], capture_output=True, text=True)
        if job.returncode != 0:
            sys.exit(f"error: sbatch {script} failed: {job.stderr.strip()}")
        print(f"{run}: submitted as job {job.stdout.strip()}", flush=True)
    while args.wait and slurm_queue(preset):
        time.sleep(5)
    analyse_finished(preset)
