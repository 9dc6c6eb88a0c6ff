#!/usr/bin/python3
"""make compare-lammps: flatchute against LAMMPS from the same states, and each contact-model reading alone.

The same grains are given to both codes: a pack settled at θ = 0 from the paper's drop (four seeds
at 16°, two at 14°), tilted to 14° and 16°, and a developed 21° flow. flatchute runs with its default readings of the
contact law ("flatchute"), with all four of LAMMPS's ("lammps": the variant that follows LAMMPS's own
trajectories to round-off, tests/unit/test_lammps_variant.cpp), and with each of LAMMPS's alone; LAMMPS
(Debian's `lmp`, pipeline/lammps/channel.lmp) runs where its cost allows. Every run writes its series
(time, translational kinetic energy per grain, mean v_x); `report` reduces them to the table and the
figure of docs/fidelity.md, from the series committed under docs/fidelity/series/; `maps` measures the
finished runs' roll pair, layering and ν̄ with flatchute-analyze (LAMMPS's from its restart files made
into snapshots) into docs/fidelity/maps.md.

    python3 -m pipeline.comparison.runner run [--only NAME ...] [--deadline-minutes M] [--jobs 2] [--nice N]
    python3 -m pipeline.comparison.runner report
    python3 -m pipeline.comparison.runner maps
    python3 -m pipeline.comparison.runner list

`run` runs what is missing, two simulations at a time on one thread each, resuming unfinished ones
from their checkpoints, LAMMPS's from its restart files (a run stopped by the deadline loses at most
its last 10 time units; a LAMMPS run continues statistically, not bit for bit). Runs live
in build/compare-lammps/; each finished one's series is copied, decimated to one row per time unit,
to docs/fidelity/series/NAME.csv. A run that another `run` is running is left to it (a lock per run in
build/compare-lammps/locks/, held by the simulation too). Units: time sqrt(D/g), energy mgD per grain,
velocity sqrt(gD).
"""
import argparse
import csv
import glob
import os
import re
import shutil
import signal
import subprocess
import sys
import time

from pipeline import ROOT
from pipeline.comparison.lammps_model import (LAMMPS_INPUTS, channel_command, mpirun_lmp, resolved_config,
                                              write_lammps_data_from_snapshot, write_snapshot_from_lammps_dump)
from pipeline.comparison.names import NAMES, label, start_name
from pipeline.results import read_summary, records

SIM = os.path.join(ROOT, "build", "bin", "flatchute-sim")
WORK = os.path.join(ROOT, "build", "compare-lammps")
SERIES = os.path.join(ROOT, "docs", "fidelity", "series")
CHANNEL = os.path.join(ROOT, "data", "presets", "channel.toml")

# The readings of contact.model: flatchute's default and LAMMPS's (docs/model.md).
LAMMPS_READING = {"sliding_spring": "force_minus_dashpot", "spring_turn": "project",
                  "dashpot_velocity": "half_step", "damping": "mean_pair"}
MODELS = {"flatchute": {}, "lammps": LAMMPS_READING}
MODELS.update({f"only-{k}": {k: v} for k, v in LAMMPS_READING.items()})

# The starting states, made by flatchute from the paper's drop: settled at θ = 0 (the grains at rest
# after 30 time units), and a flow developed at 21° from a slow plug flow (the quick preset's start).
STATES = {
    "settled-s1": ["geometry.angle_deg=0", "run.seed=1", "run.duration=30", "initial.drop_height=0.7"],
    "settled-s2": ["geometry.angle_deg=0", "run.seed=2", "run.duration=30", "initial.drop_height=0.7"],
    "settled-s3": ["geometry.angle_deg=0", "run.seed=3", "run.duration=30", "initial.drop_height=0.7"],
    "settled-s4": ["geometry.angle_deg=0", "run.seed=4", "run.duration=30", "initial.drop_height=0.7"],
    "developed-21": ["geometry.angle_deg=21", "run.seed=1", "run.duration=200", "initial.stream_velocity=8.0"],
}


def run_list():
    """Every comparison run, in the order `run` takes them (the decisive ones first)."""
    runs = []

    def add(angle, state, model, duration, code="flatchute", snapshot_every=10, suffix=""):
        name = f"a{angle}-{state}-{'lammps-code' if code == 'lammps' else model}{suffix}"
        runs.append({"name": name, "angle": angle, "state": state, "model": model, "duration": duration,
                     "code": code, "snapshot_every": snapshot_every})
    # Snapshots every time unit at 21°, for the roll pair's maps (docs/analysis.md).
    add(21, "developed-21", "flatchute", 100, snapshot_every=1)
    add(21, "developed-21", "lammps", 100, snapshot_every=1)
    add(21, "developed-21", "lammps", 20, code="lammps")
    # LAMMPS itself from the same settled pack, right after our two readings of it: the arbiter of
    # which reading's flow is LAMMPS's (it goes on from restart files, so it advances across sittings).
    add(16, "settled-s1", "lammps", 500)
    add(16, "settled-s1", "flatchute", 500)
    add(16, "settled-s1", "lammps", 500, code="lammps")
    add(21, "developed-21", "lammps", 100, code="lammps", suffix="-100")
    # One realisation does not tell the readings apart at 16°: LAMMPS and the variant, the same model,
    # part by chaos within 10 time units of the settled pack, and LAMMPS's flow then stays fast where
    # the variant's decays (docs/fidelity.md). Four packs per reading give the odds of each branch;
    # 14° (both readings and LAMMPS from pack s1) comes after the variant's second pack.
    add(16, "settled-s2", "lammps", 500)
    add(14, "settled-s1", "lammps", 500)
    add(14, "settled-s1", "flatchute", 500)
    add(14, "settled-s1", "lammps", 500, code="lammps")
    # Each of LAMMPS's readings alone where the readings differ systematically (21°: its four together
    # flow 2 % faster than ours, chance 0.8 %): which one makes the difference.
    for model in ("only-sliding_spring", "only-damping", "only-dashpot_velocity", "only-spring_turn"):
        add(21, "developed-21", model, 100, snapshot_every=1)
    add(16, "settled-s2", "flatchute", 500)
    for state in ("settled-s3", "settled-s4"):
        add(16, state, "lammps", 500)
        add(16, state, "flatchute", 500)
    for model in ("only-sliding_spring", "only-damping", "only-dashpot_velocity", "only-spring_turn"):
        add(16, "settled-s1", model, 500)
    add(14, "settled-s2", "lammps", 500)
    add(14, "settled-s2", "flatchute", 500)
    return runs


# What each run is, in the words of docs/fidelity.md.
def state_file(name):
    return os.path.join(WORK, "states", f"{name}.h5")


def sim_command(out, sets, resume):
    cmd = [SIM, "--config", CHANNEL, "--out", out, "--threads", "1", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    return cmd + (["--resume"] if resume else [])


def state_job(name):
    out = os.path.join(WORK, "states", name)
    duration = float(next(s for s in STATES[name] if s.startswith("run.duration=")).split("=")[1])
    sets = STATES[name] + [f"output.snapshot_every={duration / 2}", f"output.checkpoint_every={duration / 2}"]
    return {"name": f"state {name}", "out": out, "sets": sets, "product": state_file(name),
            "finish": lambda: shutil.copy(os.path.join(out, "snapshots", sorted(os.listdir(os.path.join(out, "snapshots")))[-1]),
                                          state_file(name))}


def run_job(r):
    out = os.path.join(WORK, r["name"])
    if r["code"] == "lammps":
        return {"name": r["name"], "out": out, "lammps": r, "product": os.path.join(SERIES, f"{r['name']}.csv")}
    sets = [f"geometry.angle_deg={r['angle']}", "initial.kind=\"file\"", f"initial.file=\"{state_file(r['state'])}\"",
            f"run.duration={r['duration']}", "output.checkpoint_every=10", f"output.snapshot_every={r['snapshot_every']}",
            "output.series_every=0.1"]
    sets += [f"contact.model.{k}=\"{v}\"" for k, v in MODELS[r["model"]].items()]
    return {"name": r["name"], "out": out, "sets": sets, "product": os.path.join(SERIES, f"{r['name']}.csv"),
            "finish": lambda: decimate(os.path.join(out, "series.csv"), os.path.join(SERIES, f"{r['name']}.csv"),
                                       "step,time,kinetic_energy,mean_vx")}


def decimate(source, target, header=""):
    """Our series.csv, one row per time unit (time, kinetic energy, mean v_x), with the units stated."""
    os.makedirs(os.path.dirname(target), exist_ok=True)
    rows = records(source)
    with open(target + ".part", "w") as f:
        f.write("time,kinetic_energy,mean_vx\n# units: time sqrt(D/g); kinetic_energy: mean translational kinetic energy "
                "per grain (mgD); mean_vx sqrt(gD)\n# source: flatchute-sim series.csv, every 1 time unit\n")
        for r in rows:
            t = float(r["time"])
            if abs(t - round(t)) < 1e-6:
                f.write(f"{round(t)},{float(r['kinetic_energy']):.6g},{float(r['mean_vx']):.6g}\n")
    os.replace(target + ".part", target)


# LAMMPS runs write a restart file every 10 time units: one stopped by a deadline goes on from its
# last (pipeline/lammps/channel.lmp, a statistically equivalent continuation).
LAMMPS_DT, LAMMPS_RESTART_EVERY = 1e-4, 100000
RESTART_INTERVAL = LAMMPS_RESTART_EVERY * LAMMPS_DT  # sqrt(D/g)
# `maps` measures the x-averaged maps and profiles of a run (ours from its snapshots, LAMMPS's from its
# restart files) over its last MAP_WINDOW time units (all of a shorter run), in MAP_BLOCKS blocks: a
# LAMMPS run continued across sittings keeps the restarts of that window (lammps_restart).
MAP_BLOCKS, MAP_WINDOW = 5, 200.0
MAP_QUANTITIES = [("roll_amplitude", "roll pair (sqrt(gD))"), ("roll_blocks_same_sign", "same sign (of 5 blocks)"),
                  ("layering", "layering"), ("bulk_packing_fraction", "ν̄"), ("kinetic_energy", "KE (mgD)")]


def map_start(r):
    return max(RESTART_INTERVAL, r["duration"] - MAP_WINDOW)


def lammps_restarts(out):
    """[(step, path)] of a LAMMPS run's restart files, by step."""
    return sorted((int(p.rsplit(".", 1)[1]), p) for p in glob.glob(os.path.join(out, "restart.*"))
                  if p.rsplit(".", 1)[1].isdigit())


def lammps_restart(out, keep_from):
    """(step, path) of the restart a LAMMPS run goes on from, or None: its newest restart file written
    in full (a run killed while writing one leaves it shorter than the one before). Removes that short
    one, and the others but the last two and those from t = keep_from on (the maps' window)."""
    found = lammps_restarts(out)
    if len(found) >= 2 and os.path.getsize(found[-1][1]) < 0.9 * os.path.getsize(found[-2][1]):
        os.remove(found.pop()[1])
    for step, older in found[:-2]:
        if step * LAMMPS_DT < keep_from - 1e-9:
            os.remove(older)
    return found[-1] if found else None


def lammps_series_rows(path):
    """A LAMMPS series' rows by time (a piece continued from a restart appends its own title line and
    repeats the rows from the restart's step on: the later row of a time is kept)."""
    rows = {}
    for r in csv.DictReader(l.lstrip("# ") for l in open(path)):
        try:
            rows[float(r["time"])] = r
        except ValueError:
            continue  # a piece's title line
    return [rows[t] for t in sorted(rows)]


def lammps_command(r, out):
    """LAMMPS's run r: the channel of the flatchute run of the same settings (its resolved config), from
    the state's data file or from its latest restart."""
    config = resolved_config(SIM, CHANNEL, [f"geometry.angle_deg={r['angle']}", f"integration.dt={LAMMPS_DT!r}"])
    data, series = os.path.join(out, "state.data"), os.path.join(out, "series.csv")
    cmd = channel_command(config, data, round(r["duration"] / LAMMPS_DT), series, 10000)
    cmd += ["-var", "restart_every", str(LAMMPS_RESTART_EVERY), "-var", "restart_stem", os.path.join(out, "restart")]
    restart = lammps_restart(out, map_start(r)) if os.path.exists(series) else None
    if restart:
        step, path = restart
        print(f"[{time.strftime('%H:%M:%S')}] {r['name']}: LAMMPS goes on from its restart at t = {step * LAMMPS_DT:g}",
              flush=True)
        cmd += ["-var", "resume", "1", "-var", "restart_from", path, "-var", "series_mode", "append"]
    else:
        geometry = config["geometry"]
        write_lammps_data_from_snapshot(state_file(r["state"]), data, geometry["length"], geometry["width"])
    return cmd


def lammps_finish(out, target):
    rows = lammps_series_rows(os.path.join(out, "series.csv"))
    os.makedirs(os.path.dirname(target), exist_ok=True)
    with open(target + ".part", "w") as f:
        f.write("time,kinetic_energy,mean_vx\n# units: time sqrt(D/g); kinetic_energy: mean translational kinetic energy "
                "per grain (mgD); mean_vx sqrt(gD)\n# source: LAMMPS 20220106 (pipeline/lammps/channel.lmp), every 1 time "
                "unit\n")
        for r in rows:
            f.write(f"{round(float(r['time']))},{float(r['kinetic_energy']):.6g},{float(r['vx']):.6g}\n")
    os.replace(target + ".part", target)


def claim(name):
    """An exclusive lock on run `name` (WORK/locks/NAME.lock: outside the run's folder, which a fresh
    start empties), held by the returned file and by every process it is passed to; None when another
    compare job holds it. LAMMPS has no lock of its own, and two jobs appending to one run's restarts and
    series would spoil it."""
    import fcntl
    os.makedirs(os.path.join(WORK, "locks"), exist_ok=True)
    f = open(os.path.join(WORK, "locks", f"{name}.lock"), "w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.close()
        return None
    return f


SKIPPED = []  # the runs another compare job was running


def lower_priority(pid, nice):
    """Gives process `pid`, alone in its session, the CPU priority `nice`. Linux shares the CPU between
    sessions first (autogroups), then between the processes of each, so a plain nice would not make a
    comparison run yield to the campaign's, each in a session of its own: the session's nice does (its
    children, LAMMPS under mpirun, share it). Without autogroups, the process's own nice."""
    try:
        with open(f"/proc/{pid}/autogroup", "w") as f:
            f.write(str(nice))
    except OSError:
        os.setpriority(os.PRIO_PROCESS, pid, nice)


def start(job, nice=0):
    """The job's process, started in a session of its own at CPU priority `nice`; None when it is done
    already or another compare job runs it."""
    if os.path.exists(job["product"]):
        return None
    lock = claim(job["name"])
    if lock is None:
        print(f"[{time.strftime('%H:%M:%S')}] {job['name']}: another compare job is running it, left to that one",
              flush=True)
        SKIPPED.append(job["name"])
        return None
    os.makedirs(job["out"], exist_ok=True)
    log = open(os.path.join(job["out"], "stdout.log"), "a")
    if "lammps" in job:
        cmd = lammps_command(job["lammps"], job["out"])
        env = dict(os.environ, OMP_NUM_THREADS="1")
    else:
        resume = os.path.exists(os.path.join(job["out"], "checkpoint.h5"))
        cmd = sim_command(job["out"], job["sets"], resume)
        if not resume:
            shutil.rmtree(job["out"]), os.makedirs(job["out"])
            log = open(os.path.join(job["out"], "stdout.log"), "a")
        env = dict(os.environ)
    print(f"[{time.strftime('%H:%M:%S')}] start {job['name']}", flush=True)
    # The simulation holds the lock too (it outlives this job if this job is killed); this job, until finish.
    job["lock"] = lock
    p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=job["out"], pass_fds=(lock.fileno(),),
                         start_new_session=True)
    if nice:
        lower_priority(p.pid, nice)
    return p


def finish(job, code):
    job.pop("lock").close()
    if code != 0:
        print(f"[{time.strftime('%H:%M:%S')}] {job['name']} FAILED (exit {code}); see {job['out']}/stdout.log", flush=True)
        return False
    if "lammps" in job:
        lammps_finish(job["out"], job["product"])
    else:
        job["finish"]()
    print(f"[{time.strftime('%H:%M:%S')}] done {job['name']}", flush=True)
    return True


STOP = []  # set by SIGTERM/SIGINT: the running simulations stop (resumably) as at the deadline


def stop_queue(number, frame):
    STOP.append(number)
    print(f"signal {number}: every running simulation stops at its next checkpoint", flush=True)


def run_queue(jobs, parallel, deadline, nice=0):
    pending, running, failed = list(jobs), [], 0
    while pending or running:
        if STOP:
            deadline = min(deadline, time.time())
        while pending and len(running) < parallel and time.time() < deadline:
            job = pending.pop(0)
            p = start(job, nice)
            if p is not None:
                running.append((job, p))
        if not running:
            break
        time.sleep(5)
        for job, p in list(running):
            if p.poll() is not None:
                running.remove((job, p))
                if STOP:  # a simulation stopped by the signal exits 0 too: it is resumed, not finished
                    print(f"[{time.strftime('%H:%M:%S')}] {job['name']} stopped, resumable", flush=True)
                    continue
                failed += not finish(job, p.returncode)
        if time.time() >= deadline:
            for job, p in running:
                print(f"[{time.strftime('%H:%M:%S')}] deadline: {job['name']} stopped, resumable", flush=True)
                p.send_signal(signal.SIGTERM)
                p.wait()
            return failed, True
    return failed, bool(pending)


def cmd_run(args):
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, stop_queue)
    deadline = time.time() + 60 * args.deadline_minutes if args.deadline_minutes else float("inf")
    runs = [r for r in run_list() if not args.only or r["name"] in args.only]
    needed = sorted({r["state"] for r in runs})
    os.makedirs(os.path.join(WORK, "states"), exist_ok=True)
    failed, stopped = run_queue([state_job(s) for s in needed], args.jobs, deadline, args.nice)
    if failed or stopped:
        sys.exit("the starting states are not all made")
    failed, stopped = run_queue([run_job(r) for r in runs], args.jobs, deadline, args.nice)
    print(f"{failed} failed; {'stopped at the deadline' if stopped else 'all done'}"
          + (f"; left to the other compare job that runs them: {', '.join(SKIPPED)}" if SKIPPED else ""))
    sys.exit(1 if failed else 0)


def read_series(name):
    """A run's committed series: the finished one, or else the part of a run still going (.partial.csv)."""
    path = os.path.join(SERIES, f"{name}.csv")
    if not os.path.exists(path):
        path = os.path.join(SERIES, f"{name}.partial.csv")
    if not os.path.exists(path):
        return None
    rows = records(path)
    return [(float(r["time"]), float(r["kinetic_energy"]), float(r["mean_vx"])) for r in rows] or None


def window_mean(series, t0, t1, column):
    values = [row[column] for row in series if t0 <= row[0] <= t1]
    return sum(values) / len(values) if values else None


def cmd_report(args):
    from pipeline.comparison.report import write_report  # matplotlib only where a report is drawn
    # The runs still going (or stopped at a deadline) are reported as far as they got.
    for r in run_list():
        done = os.path.join(SERIES, f"{r['name']}.csv")
        ours = os.path.join(WORK, r["name"], "series.csv")
        if not os.path.exists(done) and r["code"] == "flatchute" and os.path.exists(ours):
            decimate(ours, os.path.join(SERIES, f"{r['name']}.partial.csv"), "")
        elif not os.path.exists(done) and r["code"] == "lammps" and os.path.exists(ours):
            lammps_finish(os.path.dirname(ours), os.path.join(SERIES, f"{r['name']}.partial.csv"))
        elif os.path.exists(done) and os.path.exists(os.path.join(SERIES, f"{r['name']}.partial.csv")):
            os.remove(os.path.join(SERIES, f"{r['name']}.partial.csv"))
    write_report(run_list(), read_series, window_mean, os.path.join(ROOT, "docs", "fidelity"))


def lammps_snapshots(r, out, start):
    """out (a flatchute run directory for flatchute-analyze) from LAMMPS run r's restarts from t = start
    on; the number of instants it holds."""
    src = os.path.join(WORK, r["name"])
    restarts = [(step, p) for step, p in lammps_restarts(src) if step * LAMMPS_DT >= start - 1e-9]
    if len(restarts) < 2 * MAP_BLOCKS:
        return len(restarts)
    import h5py
    with h5py.File(state_file(r["state"]), "r") as f:
        config = f.attrs["config"]
    for key in ("snapshot_every", "checkpoint_every"):
        config = re.sub(rf"(?m)^{key} = .*$", f"{key} = {RESTART_INTERVAL!r}", config)
    config = re.sub(r"(?m)^angle_deg = .*$", f"angle_deg = {float(r['angle'])!r}", config)
    os.makedirs(os.path.join(out, "snapshots"), exist_ok=True)
    with open(os.path.join(out, "config.toml"), "w") as f:
        f.write(config)
    with open(os.path.join(out, "series.csv"), "w") as f:  # flatchute's columns; LAMMPS's series has three
        f.write("# units: time sqrt(D/g); kinetic_energy mgD; mean_vx sqrt(gD); the other columns are not measured\n"
                "step,time,kinetic_energy,mean_vx,mean_distance_x,pair_contacts,wall_contacts\n")
        for row in lammps_series_rows(os.path.join(src, "series.csv")):
            t = float(row["time"])
            f.write(f"{round(t / LAMMPS_DT)},{t!r},{row['kinetic_energy']},{row['vx']},nan,nan,nan\n")
    dump = os.path.join(out, "dump.txt")
    for step, restart in restarts:
        snapshot = os.path.join(out, "snapshots", f"snap_{step // LAMMPS_RESTART_EVERY:06d}.h5")
        if os.path.exists(snapshot):  # converted by an earlier call
            continue
        subprocess.run(mpirun_lmp() + ["-in", os.path.join(LAMMPS_INPUTS, "restart_dump.lmp"), "-log", "none", "-screen",
                                       "none", "-var", "restart", restart, "-var", "dump", dump], check=True)
        write_snapshot_from_lammps_dump(dump, snapshot, config, step * LAMMPS_DT)
        os.remove(dump)
    return len(restarts)


def map_instants(r, first):
    """The run directory flatchute-analyze reads for run r's maps, and its instants from t = first on
    (ours: its snapshots; LAMMPS's: its restarts, converted); None when the run is not there or not done."""
    src = os.path.join(WORK, r["name"])
    if not os.path.isdir(src) or not os.path.exists(os.path.join(SERIES, f"{r['name']}.csv")):
        return None
    if r["code"] == "lammps":
        out = os.path.join(WORK, "maps", r["name"])
        return out, lammps_snapshots(r, out, first)
    times = [int(m.group(1)) * r["snapshot_every"] for m in
             (re.fullmatch(r"snap_(\d{6})\.h5", n) for n in os.listdir(os.path.join(src, "snapshots"))) if m]
    return src, sum(1 for t in times if t >= first - 1e-9)


def cmd_maps(args):
    rows = []
    for r in run_list():
        first = map_start(r)
        found = map_instants(r, first)
        if found is None:
            continue
        run_dir, count = found
        if count < 2 * MAP_BLOCKS:
            print(f"{r['name']}: {count} instants from t = {first:g}, fewer than the {2 * MAP_BLOCKS} the blocks need: skipped")
            continue
        analysis = os.path.join(WORK, "maps", r["name"], "analysis")
        subprocess.run([os.path.join(ROOT, "build", "bin", "flatchute-analyze"), run_dir, "--source", "snapshots",
                        "--from", repr(first), "--blocks", str(MAP_BLOCKS), "--out", analysis],
                       check=True, stdout=subprocess.DEVNULL)
        rows.append((r, count, first, read_summary(os.path.join(analysis, "summary.csv"))))
        print(f"{r['name']}: {count} instants analysed")
    path = os.path.join(ROOT, "docs", "fidelity", "maps.md")
    with open(path + ".part", "w") as f:
        f.write("The runs' x-averaged maps and profiles by flatchute-analyze (`python3 -m pipeline.comparison.runner maps`) over "
                f"their last {MAP_WINDOW:g} time units (all of a shorter run), in {MAP_BLOCKS} blocks, the errors the "
                "blocks' standard error: ours from their snapshots, LAMMPS's from its restart files (one every 10 time "
                "units) as snapshots. Units: sqrt(gD), mgD.\n\n| θ, start | code, contact.model | instants (t, sqrt(D/g)) | regime | "
                + " | ".join(label for _, label in MAP_QUANTITIES) + " |\n" + "|---" * (4 + len(MAP_QUANTITIES)) + "|\n")
        for r, count, first, s in rows:
            cells = [f"{s[q][0]:.3g} ± {s[q][1]:.2g}" if s[q][1] > 0 else f"{s[q][0]:.3g}" for q, _ in MAP_QUANTITIES]
            every = RESTART_INTERVAL if r["code"] == "lammps" else r["snapshot_every"]
            last = first + (count - 1) * every
            f.write(f"| {r['angle']}°, {start_name(r['state'])} | {NAMES[label(r)]} | {count}: {first:g} … {last:g} | {s['regime'][2]} | "
                    + " | ".join(cells) + " |\n")
    os.replace(path + ".part", path)
    print(f"written: {path}")


def cmd_list(args):
    for r in run_list():
        done = os.path.exists(os.path.join(SERIES, f"{r['name']}.csv"))
        partial = read_series(r["name"])
        print(f"{r['name']:45s} {'done' if done else (f'to t = {partial[-1][0]:g}' if partial else 'to run')}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run the missing comparison runs")
    r.add_argument("--only", nargs="*", help="run names (see `list`)")
    r.add_argument("--deadline-minutes", type=float, default=0, help="stop (resumably) after this many minutes")
    r.add_argument("--jobs", type=int, default=2, help="simulations at once, one thread each")
    r.add_argument("--nice", type=int, default=0, choices=range(0, 20), metavar="0..19",
                   help="CPU priority of the simulations (e.g. 5: they yield most of the cores to a campaign's runs)")
    r.set_defaults(func=cmd_run)
    sub.add_parser("report", help="table and figure of docs/fidelity.md from the committed series").set_defaults(func=cmd_report)
    sub.add_parser("maps", help="the finished runs' roll pair, layering and ν̄ by flatchute-analyze, LAMMPS's "
                   "from its restarts (docs/fidelity/maps.md)").set_defaults(func=cmd_maps)
    sub.add_parser("list", help="the runs and whether their series is in").set_defaults(func=cmd_list)
    args = ap.parse_args()
    if not os.path.exists(SIM):
        sys.exit(f"error: {SIM} not found; run `make build` first")
    args.func(args)


if __name__ == "__main__":
    main()
