#!/usr/bin/python3
"""make campaign / campaign-status / campaign-commit: a preset's simulations in resumable segments.

    campaign.py run    --preset paper --hours H [--jobs 2]          (this machine)
    campaign.py run    --preset paper --scheduler slurm [--time 04:00:00] [--partition P] [--account A]
    campaign.py status --preset paper [--scheduler slurm]
    campaign.py commit --preset paper

`run` restores the committed progress (data/campaign/PRESET/NAME/: checkpoint, series, averages) of every
unfinished run into WORK/runs/PRESET/, then simulates what is not done, one segment at a time per run,
each on one thread (the last runs on the free cores' too) through the event log (pipeline/step.py). A
segment ends when its run is finished or when it is sent SIGTERM: the simulation finishes its stretch
of steps, writes a checkpoint and exits, and the next segment resumes it to the same bytes.
- on this machine, `--jobs` runs at a time until the deadline (H hours from now), when every running
  segment is sent SIGTERM; every `--progress-every` seconds a line per running simulation. Once no
  run waits, a slot that a finished run frees goes to a run still going: stopped at its next step,
  it resumes on more threads (the same bytes);
- with Slurm, one batch job per run (`sbatch`, one CPU, `--time`), signalled `--grace` seconds before
  its wall-time (`--signal=B:TERM@grace`); a job whose run is not finished submits the next one.
  `run --wait` stays until the queue holds none of the preset's jobs.
A run that finishes is analysed by the next `run`, `status` or `commit` (on this machine: at once).
`commit` copies, for each finished run, its analysis tables (one over 2 MiB gzipped, as NAME.csv.gz), averages.h5 (its grids in single precision:
pipeline/single_precision.py; left out, with averages.txt saying why, when even that is over 2 MiB), series.csv and event-log lines to data/results/PRESET/NAME/, and for each unfinished one its checkpoint, series and averages to
data/campaign/PRESET/NAME/ (removed once the run is finished): `git add data/` and commit.
`status` prints each run's state, simulated time and the hours left at its measured speed (a running
run's at its speed now; with Slurm, the job's state in the queue too).
"""
import argparse
import contextlib
import csv
import gzip
import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time

import campaign_estimate
import committed
from results import records
from stop_rule import REST_KINETIC_ENERGY, rest_interval

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = "/usr/bin/python3"
STOP = False  # set by SIGTERM/SIGINT to the local campaign


class Preset:
    def __init__(self, args):
        name, self.name, self.build = args.preset, args.preset, os.path.abspath(args.build)
        self.work = os.path.abspath(args.work or args.build)
        self.runs_dir = os.path.join(ROOT, "data", "runs", name)
        manifest = os.path.join(self.runs_dir, "manifest.csv")
        if not os.path.exists(manifest):
            sys.exit(f"error: {manifest} is missing: `make runs PRESET={name}` writes it")
        with open(manifest) as f:
            rows = list(csv.DictReader(f))
        self.runs = [r["name"] for r in rows]
        self.groups = sorted({r["group"] for r in rows})
        self.group_runs = {g: [r["name"] for r in rows if r["group"] == g] for g in self.groups}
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
            os.path.exists(os.path.join(self.committed_results, run, "summary.csv"))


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


def longest_first(preset, runs):
    """The runs by their hours left, longest first (the cost model, pipeline/campaign_estimate.py, from
    the paper campaign's measured runs; what a run has simulated already comes off): the schedule with
    the shortest makespan a greedy one gets. Preset order when there is no committed campaign to go by."""
    if not os.path.isdir(campaign_estimate.REFERENCE):
        return list(runs)
    references = campaign_estimate.references_of(campaign_estimate.REFERENCE)
    if not references:
        return list(runs)
    predicted = {r[0]: (r[4], r[2]) for r in campaign_estimate.predictions(preset.name, references)}

    def left(run):
        hours, t_end = predicted.get(run, (0.0, 1.0))
        done = last_time(os.path.join(preset.run_dir(run), "series.csv"))
        return hours * max(0.0, 1 - done / t_end) if t_end > 0 else hours
    return sorted(runs, key=lambda r: -left(r))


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


def simulate_command(preset, run, threads=1):
    cfg = os.path.join(preset.runs_dir, f"{run}.toml")
    out = preset.run_dir(run)
    return [PY, os.path.join(ROOT, "pipeline", "step.py"), "--log", preset.events, "--binaries",
            os.path.join(preset.build, "bin"), "--name", f"simulate:{run}", "--in", cfg, "--out-dir", out,
            "--config", os.path.join(out, "config.toml"), "--keep-on-failure",
            "--touch", os.path.join(preset.sim_dir, f"{run}.done"), "--done-file", os.path.join(out, "finished.txt"),
            "--", os.path.join(preset.build, "bin", "flatchute-sim"), "--config", cfg, "--out", out, "--resume",
            "--progress-every", "60", "--label", run, "--threads", str(threads)]


def log_speed(preset, run, t0, t1, seconds):
    with open(preset.speeds, "a") as f:
        f.write(json.dumps({"run": run, "from": t0, "to": t1, "seconds": seconds}) + "\n")


def analyse(preset, run):
    subprocess.run(["make", "--no-print-directory", f"PRESET={preset.name}", f"BUILD={preset.build}",
                    f"WORK={preset.work}", os.path.join(preset.results, run, "summary.csv")], cwd=ROOT, check=False)


def analyse_finished(preset):
    """Analyse every run whose simulation finished and that has no analysis yet."""
    for run in preset.runs:
        if os.path.exists(os.path.join(preset.sim_dir, f"{run}.done")) and \
                not os.path.exists(os.path.join(preset.results, run, "summary.csv")):
            analyse(preset, run)


def segment(preset, run, length=None, threads=1, until=None):
    """Simulate one run until it is finished, signalled, or `length` (sqrt(D/g)) further on (or at `until`,
    the end of a segment begun before); log its speed; return the exit status (0: finished, 75: stopped,
    to be resumed)."""
    t0, started = last_time(os.path.join(preset.run_dir(run), "series.csv")), time.time()
    end = until if until is not None else None if length is None else t0 + length
    stops = {signal.SIGTERM, signal.SIGINT}
    signal.pthread_sigmask(signal.SIG_BLOCK, stops)  # held until step.py is started (it holds them on)
    with open(os.path.join(preset.sim_dir, f"{run}.log"), "a") as log:
        p = subprocess.Popen(simulate_command(preset, run, threads), stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
        for sig in stops:
            signal.signal(sig, lambda number, frame: p.send_signal(signal.SIGTERM))  # step.py passes it on
        signal.pthread_sigmask(signal.SIG_UNBLOCK, stops)
        while end is not None and p.poll() is None:
            if last_time(os.path.join(preset.run_dir(run), "series.csv")) >= end:
                p.send_signal(signal.SIGTERM)
                break
            time.sleep(0.05)
        rc = p.wait()
        signal.pthread_sigmask(signal.SIG_BLOCK, stops)  # held from here on, as in step.py: nothing left to stop
    t1 = last_time(os.path.join(preset.run_dir(run), "series.csv"))
    log_speed(preset, run, t0, t1, time.time() - started)
    return rc


def cmd_segment(args):
    """One segment of one run (the body of a Slurm job, or of a local job)."""
    preset = Preset(args)
    os.makedirs(preset.sim_dir, exist_ok=True)
    rc = segment(preset, args.run, args.length, args.threads, args.until)
    t = last_time(os.path.join(preset.run_dir(args.run), "series.csv"))
    print(f"[{time.strftime('%H:%M:%S')}] {args.run}: {state_word(rc)} at t = {t:g}", flush=True)
    if rc == 75 and args.resubmit:
        job = subprocess.run(["sbatch", "--parsable", args.resubmit], capture_output=True, text=True)
        print(f"{args.run}: next segment {'is job ' + job.stdout.strip() if job.returncode == 0 else 'NOT submitted: ' + job.stderr.strip()}",
              flush=True)
        sys.exit(job.returncode)
    sys.exit(rc)


# A segment's exit status: done, stopped (resumable), left alone (its directory is another process's:
# flatchute-sim and step.py exit 3), or anything else, failed.
LEFT_ALONE = 3


def state_word(rc):
    return {0: "done", 75: "stopped, to be resumed",
            LEFT_ALONE: "left alone: another campaign is running it"}.get(rc, f"FAILED (exit {rc})")


def failed(rc):
    return rc not in (0, 75, LEFT_ALONE)


def segment_command(args, run, resubmit=None, threads=1, until=None):
    cmd = [PY, os.path.abspath(__file__), "segment", "--preset", args.preset, "--run", run, "--build",
           os.path.abspath(args.build), "--work", os.path.abspath(args.work or args.build), "--data", args.data,
           "--threads", str(threads)]
    if until is not None:
        cmd += ["--until", repr(until)]
    elif args.segment_time:
        cmd += ["--length", str(args.segment_time)]
    return cmd + (["--resubmit", resubmit] if resubmit else [])


def cmd_run(args):
    preset = Preset(args)
    os.makedirs(preset.sim_dir, exist_ok=True)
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


def last_progress(preset, run):
    """The simulation's latest progress line in the run's log ("[run] step ... ETA ...")."""
    path = os.path.join(preset.sim_dir, f"{run}.log")
    with open(path, "rb") as f:
        f.seek(0, 2)
        f.seek(max(0, f.tell() - 2048))
        lines = [l for l in f.read().decode(errors="replace").splitlines() if l.startswith(f"[{run}] step")]
    return lines[-1] if lines else f"[{run}] starting"


def stop_campaign(number, frame):
    global STOP
    STOP = True
    print(f"signal {number}: every running simulation stops at its next checkpoint", flush=True)


def start_segment(command):
    """A segment in a session of its own, started with SIGTERM and SIGINT held (blocked): one that
    arrives while Python is still starting, before the segment can pass it on, waits for it instead of
    killing it (which left the run neither stopped nor failed, and dropped it from the campaign)."""
    stops = {signal.SIGTERM, signal.SIGINT}
    return subprocess.Popen(command, cwd=ROOT, start_new_session=True,
                            preexec_fn=lambda: signal.pthread_sigmask(signal.SIG_BLOCK, stops))


def start_runs(args, preset, pending, running, threads, deadline, ends):
    """Starts pending runs while a slot is free, before the deadline. With --segment-time, `ends` holds
    each run's segment end from its first start on: a segment stopped to resume on more threads (regrow)
    goes on to that end, not a whole segment more, and is over if its stop came past it."""
    while pending and len(running) < args.jobs and time.time() < deadline:
        run = pending.pop(0)
        t = last_time(os.path.join(preset.run_dir(run), "series.csv"))
        if args.segment_time:
            ends.setdefault(run, t + args.segment_time)
            if t >= ends[run]:
                continue
        # The last runs share the cores: a run that starts with fewer runs left than slots gets the
        # free ones as threads (the bytes do not depend on the thread count, resumed or not).
        threads[run] = max(1, args.jobs // min(args.jobs, len(running) + 1 + len(pending)))
        running[run] = start_segment(segment_command(args, run, threads=threads[run], until=ends.get(run)))
        print(f"[{time.strftime('%H:%M:%S')}] start {run} at t = "
              f"{last_time(os.path.join(preset.run_dir(run), 'series.csv')):g}"
              + (f" on {threads[run]} threads" if threads[run] > 1 else ""), flush=True)


def regrow(args, running, threads, regrowing):
    """Once nothing waits, a slot freed by a finished run goes to the runs still going: each with fewer
    threads than its share is stopped at its next step (a checkpoint) and started again on more."""
    share = args.jobs // max(1, len(running))
    for run, p in running.items():
        if threads[run] < share and run not in regrowing:
            p.send_signal(signal.SIGTERM)
            regrowing.add(run)
            print(f"[{time.strftime('%H:%M:%S')}] {run}: a core is free, stopping to resume on {share} threads",
                  flush=True)


def run_here(args, preset):
    if args.hours is None:
        sys.exit("error: --hours is required on this machine (make campaign HOURS=h)")
    deadline = time.time() + 3600 * args.hours
    for sig in (signal.SIGTERM, signal.SIGINT):  # Ctrl-C stops the campaign as the deadline does
        signal.signal(sig, stop_campaign)
    selected = selected_runs(preset, args.groups)
    pending = [r for r in selected if not preset.done(r)]
    if args.order == "longest":
        pending = longest_first(preset, pending)
    running, threads, regrowing, failures, ends = {}, {}, set(), [], {}
    progress_due = time.time() + args.progress_every
    print(f"campaign {preset.name}: {len(pending)} of {len(selected)} runs to do, {args.jobs} at a time, "
          f"until {time.strftime('%H:%M', time.localtime(deadline))}", flush=True)
    while pending or running:
        start_runs(args, preset, pending, running, threads, deadline, ends)
        time.sleep(1)
        if STOP:
            deadline = min(deadline, time.time())
        if time.time() >= deadline:
            for p in running.values():
                p.send_signal(signal.SIGTERM)
        if time.time() >= progress_due:
            for run in running:
                print(last_progress(preset, run), flush=True)
            progress_due += args.progress_every
        for run, p in list(running.items()):
            if p.poll() is not None:
                del running[run]
                if p.returncode == 0:
                    analyse(preset, run)
                elif run in regrowing and p.returncode == 75 and time.time() < deadline:
                    pending.insert(0, run)
                elif failed(p.returncode):
                    failures.append(run)
                regrowing.discard(run)
        if not pending and time.time() < deadline:
            regrow(args, running, threads, regrowing)
        if time.time() >= deadline and not running:
            break
    return failures


SBATCH = """#!/bin/bash
#SBATCH --job-name={job}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time={time}
#SBATCH --signal=B:TERM@{grace}
#SBATCH --output={log}
#SBATCH --open-mode=append
{extra}# One segment of the flatchute run {run} (written by pipeline/campaign.py): SIGTERM {grace} s before the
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


def speeds(preset):
    """Measured simulated time units per wall-clock hour, per run (its chunks together)."""
    total = {}
    if os.path.exists(preset.speeds):
        for line in open(preset.speeds):
            e = json.loads(line)
            t, s = total.get(e["run"], (0.0, 0.0))
            total[e["run"]] = (t + max(0.0, e["to"] - e["from"]), s + e["seconds"])
    return {run: 3600 * t / s for run, (t, s) in total.items() if s > 0 and t > 0}


def current_speed(preset, run, recent=600):
    """A running simulation's speed now (time units per wall-clock hour), from its latest progress line
    ("[run] step N/M t=T (..%) S steps/s ..."), when its log was written in the last `recent` seconds;
    None otherwise. Closer to what is left than the speed over all its segments, which counts the
    stretches it shared a core with other work."""
    import re
    path = os.path.join(preset.sim_dir, f"{run}.log")
    if not os.path.exists(path) or time.time() - os.path.getmtime(path) > recent:
        return None
    m = re.search(r"step (\d+)/\d+ t=([0-9.]+) .*?([0-9.]+) steps/s", last_progress(preset, run))
    if not m or int(m.group(1)) == 0:
        return None
    step, t, per_second = int(m.group(1)), float(m.group(2)), float(m.group(3))
    return 3600 * per_second * t / step


def run_status(preset, run, speed):
    cfg = os.path.join(preset.runs_dir, f"{run}.toml")
    duration = toml_value(cfg, "run", "duration", 100.0)
    window = toml_value(cfg, "averaging", "window", 500.0)
    latest = toml_value(cfg, "averaging", "latest_start", 800.0)
    run_dir = preset.run_dir(run)
    if os.path.exists(os.path.join(preset.committed_results, run, "summary.csv")) and not os.path.exists(run_dir):
        return "done (committed)", None, 0.0
    t = last_time(os.path.join(run_dir, "series.csv"))
    if not os.path.exists(os.path.join(run_dir, "series.csv")):
        t = last_time(os.path.join(preset.committed_progress, run, "series.csv"))
        source = preset.committed_progress
    else:
        source = preset.sim_dir
    finished = os.path.exists(os.path.join(run_dir, "finished.txt"))
    a = averaging_state(os.path.join(source, run))
    rest = at_rest_since(os.path.join(source, run, "series.csv"))
    if finished:
        state = "stopped" if a and a[0] == "stopped" else "done"
        left = 0.0
    elif a is None or t == 0:
        state, left = ("waiting" if t == 0 else "running"), duration - t
    elif a[0] in ("waiting", "averaging") and rest is not None:
        interval = rest_interval(toml_value(cfg, "averaging", "steady_interval", 200.0))
        state, left = f"at rest since t = {rest:g}: stopped at t ≈ {rest + interval:g} unless it moves", rest + interval - t
    elif a[0] == "waiting":
        state, left = "running, not steady yet", min(duration, latest + window) - t
    elif a[0] == "averaging":
        blocks = round(window / toml_value(cfg, "averaging", "block", 100.0))
        since = "steady since" if a[3] else "not steady by the latest start, averaging since"
        state = f"{since} t = {a[1]:g}, {a[2]} of {blocks} blocks averaged"
        left = a[1] + window - t
    else:
        state, left = a[0], 0.0
    hours = left / speed if speed else None
    return state, t, hours


def cmd_status(args):
    preset = Preset(args)
    queue = slurm_queue(preset) if args.scheduler == "slurm" else {}
    measured = speeds(preset)
    # A run not measured yet goes at the measured runs' median speed per grain: its time units per
    # hour scale as 1 / its grains (∝ its mass holdup on the preset's one channel).
    holdup = {run: toml_value(os.path.join(preset.runs_dir, f"{run}.toml"), "grains", "mass_holdup", 4.0)
              for run in preset.runs}
    per_grain = sorted(v * holdup[r] for r, v in measured.items())
    typical = per_grain[len(per_grain) // 2] if per_grain else None
    print(f"{'run':16} {'t sqrt(D/g)':>11} {'hours left':>10}  state")
    total_hours, unknown = 0.0, 0
    for run in preset.runs:
        speed = current_speed(preset, run) or measured.get(run, typical / holdup[run] if typical else None)
        state, t, hours = run_status(preset, run, speed)
        if hours is None and not state.startswith("done") and state != "stopped":
            unknown += 1
        total_hours += hours or 0.0
        if run in queue:
            state += f"; {queue[run]}"
        print(f"{run:16} {'' if t is None else f'{t:11.1f}'} {'' if hours is None else f'{hours:10.1f}'}  {state}")
    done = sum(1 for r in preset.runs if preset.done(r))
    print(f"\n{done} of {len(preset.runs)} runs done; about {total_hours:.1f} run-hours left at the measured speeds"
          + (f" ({unknown} runs without a measured speed yet)" if unknown else "")
          + f", {total_hours / max(1, args.jobs):.1f} h with {args.jobs} at a time")
    runs, particle_steps, seconds, core_seconds = committed_cost(preset)
    if runs:
        print(f"the {runs} committed runs cost {particle_steps:.3g} particle-steps in {seconds / 3600:.1f} run-hours, "
              f"{core_seconds / 3600:.1f} core-hours ({particle_steps / seconds:.3g} particle-steps/s a run; "
              f"data/results/{preset.name}/*/cost.csv)")


# No committed file is larger than this: a table over it goes in as NAME.gz (gzip without a timestamp:
# the same bytes on a rerun), which paper_figures/common.py reads as it reads NAME (an H̃ = 20 run's (y, z)
# map is 3.4 MB); averages over it even in single precision stay out (commit_averages).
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


def commit_averages(source, target):
    """TARGET/averages.h5, the run's averages with their grids in single precision; when that is still
    over LARGEST_COMMITTED_FILE (its grids' mantissas are noise, which no lossless filter shrinks: an
    H̃ = 20 run's five blocks are 3.2 MB), TARGET/averages.txt in its place, saying why and how to get it."""
    from single_precision import write_single_precision  # h5py: only here (make campaign-commit installs it)
    copy, note = os.path.join(target, "averages.h5"), os.path.join(target, "averages.txt")
    write_single_precision(source, copy)
    size = os.path.getsize(copy)
    if size <= LARGEST_COMMITTED_FILE:
        if os.path.exists(note):
            os.remove(note)
        return
    os.remove(copy)
    with open(note, "w") as f:
        f.write(f"averages.h5 is not committed: its single-precision copy is {size} bytes, over the "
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
                                            os.path.join(preset.committed_progress, run, "events.jsonl")])
            with staged(target) as partial:
                copy_files(results, partial, sorted(os.listdir(results)))
                copy_files(run_dir, partial, ["series.csv", "config.toml", "finished.txt"])
                if os.path.exists(os.path.join(run_dir, "averages.h5")):
                    commit_averages(os.path.join(run_dir, "averages.h5"), partial)
                write_events(mine, os.path.join(partial, "events.jsonl"))
                write_cost(run_dir, mine, os.path.join(partial, "cost.csv"))
            made = [os.path.join(target, f) for f in ("averages.h5", "averages.txt", "cost.csv")
                    if os.path.exists(os.path.join(target, f))]
            source = os.path.join(run_dir, "averages.h5")
            committed.record_event(preset.committed_results, f"commit:{run}", made,
                                   inputs={source: committed.sha256(source)} if os.path.exists(source) else {},
                                   note="campaign.py commit: averages.h5 with its grids in single precision "
                                        "(single_precision.py), cost.csv from the last checkpoint and the events")
            shutil.rmtree(os.path.join(preset.committed_progress, run), ignore_errors=True)
            print(f"{run}: results in {os.path.relpath(target, ROOT)}")
        elif os.path.exists(os.path.join(run_dir, "checkpoint.h5")) and not preset.done(run):
            progress = os.path.join(preset.committed_progress, run)
            mine = run_events(events, run, [os.path.join(progress, "events.jsonl")])
            with staged(progress) as partial:
                copy_files(run_dir, partial, ["checkpoint.h5", "series.csv", "averages.h5", "config.toml"])
                write_events(mine, os.path.join(partial, "events.jsonl"))
            print(f"{run}: progress (t = {last_time(os.path.join(run_dir, 'series.csv')):g}) in "
                  f"{os.path.relpath(os.path.join(preset.committed_progress, run), ROOT)}")
    commit_fits(preset)
    commit_final(preset)


def run_events(events, run, committed):
    """The run's events: those committed before (in the files `committed`: segments run on other
    machines) and this machine's log's, each once, in the order they started."""
    seen, kept = set(), []
    for e in [json.loads(l) for path in committed if os.path.exists(path) for l in open(path)] + events:
        key = (e["step"], e.get("start"))
        if e["step"] in (f"simulate:{run}", f"analyse:{run}") and key not in seen:
            seen.add(key), kept.append(e)
    return sorted(kept, key=lambda e: e.get("start") or "")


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
    simulation segments (from the event log, whichever machines they ran on), and those times their
    threads."""
    import datetime
    import re
    import h5py
    with h5py.File(os.path.join(run_dir, "checkpoint.h5"), "r") as f:  # the last one: the run's end
        grains, steps = int(f.attrs["mobile_count"]), int(f.attrs["step"])
    with open(os.path.join(run_dir, "finished.txt")) as f:
        time_end = float(re.search(r"t = ([0-9.e+-]+)", f.read()).group(1))
    segments = [((datetime.datetime.fromisoformat(e["end"]) - datetime.datetime.fromisoformat(e["start"])).total_seconds(),
                 segment_threads(e)) for e in events if e["step"].startswith("simulate:") and e.get("end")]
    seconds, core_seconds = sum(s for s, _ in segments), sum(s * n for s, n in segments)
    with open(path, "w") as f:
        f.write("grains,steps,simulated_time,particle_steps,wall_seconds,particle_steps_per_second,core_seconds\n"
                "# units: simulated_time sqrt(D/g); wall_seconds of the simulation segments (on cores shared with "
                "other work), core_seconds the same times their threads\n")
        f.write(f"{grains},{steps},{time_end:g},{grains * steps},{seconds:.0f},{grains * steps / max(seconds, 1e-9):.4g},"
                f"{core_seconds:.0f}\n")


def committed_cost(preset):
    """(runs, particle-steps, wall seconds, core seconds) over the committed runs' cost.csv (a file
    written before core_seconds was: one thread)."""
    runs, particle_steps, seconds, core_seconds = 0, 0, 0.0, 0.0
    for run in preset.runs:
        path = os.path.join(preset.committed_results, run, "cost.csv")
        if os.path.exists(path):
            row = records(path)[0]
            runs, particle_steps = runs + 1, particle_steps + int(row["particle_steps"])
            seconds += float(row["wall_seconds"])
            core_seconds += float(row.get("core_seconds") or row["wall_seconds"])
    return runs, particle_steps, seconds, core_seconds


def make_committed(preset):
    """make, drawing from the committed results (data/results/PRESET) as on any machine: nothing is
    simulated or analysed again."""
    return ["make", "--no-print-directory", f"PRESET={preset.name}", f"BUILD={preset.build}", f"WORK={preset.work}",
            f"RES_DIR={preset.committed_results}", "COMMITTED=1"]


def commit_fits(preset):
    """Each group's fits once every run of the group is done (data/results/PRESET/fits-GROUP/): the
    check's fitted rows need only their group, not the whole campaign."""
    for group in preset.groups:
        if not all(preset.done(r) for r in preset.group_runs[group]):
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
    """Once every run is done: the figures (PNG, data/results/PRESET/figures/) and the published-number
    check (data/results/PRESET/check-published.md), drawn from the committed results as `make figures`
    and `make check-published` draw them on any machine."""
    if not all(preset.done(r) for r in preset.runs):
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
        if name == "run":
            p.add_argument("--hours", type=float, help="on this machine: stop (resumably) after this many hours")
            p.add_argument("--progress-every", type=float, default=300, help="seconds between progress lines")
            p.add_argument("--time", default="04:00:00", help="Slurm: wall-time of one job (one segment)")
            p.add_argument("--grace", type=int, default=300, help="Slurm: seconds before the wall-time to checkpoint")
            p.add_argument("--partition", help="Slurm: partition (default: the cluster's)")
            p.add_argument("--account", help="Slurm: account to charge")
            p.add_argument("--wait", action="store_true", help="Slurm: stay until the preset's jobs have all left the queue")
            p.add_argument("--groups", help="comma-separated groups: run only theirs (default: every run)")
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
