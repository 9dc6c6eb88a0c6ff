"""One segment of one run: the simulation through the event log (pipeline/provenance/step.py) until
it is finished, signalled, or at the segment's end; its speed logged; a finished run analysed."""
import json
import os
import signal
import subprocess
import sys
import time

from pipeline import ROOT
from pipeline.campaign.preset import PY, Preset, last_time
from pipeline.campaign.watchdog import SILENT, Watchdog


def simulate_command(preset, run, threads=1):
    cfg = os.path.join(preset.runs_dir, f"{run}.toml")
    out = preset.run_dir(run)
    return [PY, "-m", "pipeline.provenance.step", "--log", preset.events, "--binaries",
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
                    f"WORK={preset.work}", "PROGRAMS=pinned", os.path.join(preset.results, run, "summary.csv")], cwd=ROOT, check=False)


def analyse_finished(preset):
    """Analyse every run whose simulation finished and that has no analysis yet."""
    for run in preset.runs:
        if os.path.exists(os.path.join(preset.sim_dir, f"{run}.done")) and \
                not os.path.exists(os.path.join(preset.results, run, "summary.csv")):
            analyse(preset, run)


def segment(preset, run, length=None, threads=1, until=None, silent=SILENT):
    """Simulate one run until it is finished, signalled, or `length` (sqrt(D/g)) further on (or at `until`,
    the end of a segment begun before), or until it hangs (`silent` seconds without output or CPU:
    pipeline/campaign/watchdog.py); log its speed; return the exit status (0: finished, 75: stopped,
    HUNG: killed by the watchdog, both to be resumed)."""
    series = os.path.join(preset.run_dir(run), "series.csv")
    t0, started = last_time(series), time.time()
    end = until if until is not None else None if length is None else t0 + length
    stops = {signal.SIGTERM, signal.SIGINT}
    signal.pthread_sigmask(signal.SIG_BLOCK, stops)  # held until step.py is started (it holds them on)
    log_path = os.path.join(preset.sim_dir, f"{run}.log")
    with open(log_path, "a") as log:
        p = subprocess.Popen(simulate_command(preset, run, threads), stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
        for sig in stops:
            signal.signal(sig, lambda number, frame: p.send_signal(signal.SIGTERM))  # step.py passes it on
        signal.pthread_sigmask(signal.SIG_UNBLOCK, stops)
        watch, watched = Watchdog(p.pid, [log_path, series], silent), 0.0
        while p.poll() is None:
            if end is not None and last_time(series) >= end:
                p.send_signal(signal.SIGTERM)
                break
            if time.time() - watched >= 1:
                watched = time.time()
                if watch.check():
                    note = (f"[watchdog] {run}: hung ({watch.killed}), killed; it resumes from its last "
                            f"checkpoint (docs/reliability.md)")
                    print(note, file=log, flush=True)
                    print(note, flush=True)
                    break
            time.sleep(0.05 if end is not None else 0.5)
        rc = p.wait()
        if watch.killed and rc != 0:
            rc = HUNG
        signal.pthread_sigmask(signal.SIG_BLOCK, stops)  # held from here on, as in step.py: nothing left to stop
    t1 = last_time(series)
    log_speed(preset, run, t0, t1, time.time() - started)
    return rc


def cmd_segment(args):
    """One segment of one run (the body of a Slurm job, or of a local job)."""
    preset = Preset(args)
    os.makedirs(preset.sim_dir, exist_ok=True)
    rc = segment(preset, args.run, args.length, args.threads, args.until, args.silent)
    t = last_time(os.path.join(preset.run_dir(args.run), "series.csv"))
    print(f"[{time.strftime('%H:%M:%S')}] {args.run}: {state_word(rc)} at t = {t:g}", flush=True)
    if rc in (75, HUNG) and args.resubmit:
        job = subprocess.run(["sbatch", "--parsable", args.resubmit], capture_output=True, text=True)
        print(f"{args.run}: next segment {'is job ' + job.stdout.strip() if job.returncode == 0 else 'NOT submitted: ' + job.stderr.strip()}",
              flush=True)
        sys.exit(job.returncode)
    sys.exit(rc)


# A segment's exit status: done, stopped (resumable), left alone (its directory is another process's:
# flatchute-sim and step.py exit 3), hung (killed by the watchdog, resumable), or anything else, failed.
LEFT_ALONE = 3
HUNG = 76


def state_word(rc):
    return {0: "done", 75: "stopped, to be resumed", HUNG: "hung, killed by the watchdog, to be resumed",
            LEFT_ALONE: "left alone: another campaign is running it"}.get(rc, f"FAILED (exit {rc})")


def failed(rc):
    return rc not in (0, 75, HUNG, LEFT_ALONE)


def segment_command(args, run, resubmit=None, threads=1, until=None):
    cmd = [PY, "-m", "pipeline.campaign", "segment", "--preset", args.preset, "--run", run, "--build",
           os.path.abspath(args.build), "--work", os.path.abspath(args.work or args.build), "--data", args.data,
           "--threads", str(threads), "--silent", repr(getattr(args, "silent", SILENT))]
    if until is not None:
        cmd += ["--until", repr(until)]
    elif args.segment_time:
        cmd += ["--length", str(args.segment_time)]
    return cmd + (["--resubmit", resubmit] if resubmit else [])
