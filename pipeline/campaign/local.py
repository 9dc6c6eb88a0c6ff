"""The campaign on this machine: `--jobs` segments at a time until the deadline, longest first by the
cost model, a freed slot handed to a running run as threads once nothing waits."""
import os
import signal
import subprocess
import sys
import time

from pipeline import ROOT
from pipeline.campaign import cost
from pipeline.campaign.preset import last_progress, last_time, selected_runs
from pipeline.campaign.segment import HUNG, analyse, failed, segment_command


STOP = False  # set by SIGTERM/SIGINT to the local campaign


def longest_first(preset, runs):
    """The runs by their hours left, longest first (the cost model, pipeline/campaign/cost.py, from
    the paper campaign's measured runs; what a run has simulated already comes off): the schedule with
    the shortest makespan a greedy one gets. Preset order when there is no committed campaign to go by."""
    left = cost.model_hours_left(preset, runs)
    return sorted(runs, key=lambda r: -left[r]) if left else list(runs)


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


def resumes_now(run, rc, regrowing, hangs):
    """Whether a segment that ended with `rc` goes back to the front of the queue: one stopped to resume
    on more threads, or one the watchdog killed, up to MOST_HANGS times a run (one that hangs again and
    again is failed, not resumed until the deadline)."""
    if rc == HUNG:
        hangs[run] = hangs.get(run, 0) + 1
        return hangs[run] <= MOST_HANGS
    return run in regrowing and rc == 75


MOST_HANGS = 3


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
    running, threads, regrowing, failures, ends, hangs = {}, {}, set(), [], {}, {}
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
                elif resumes_now(run, p.returncode, regrowing, hangs) and time.time() < deadline:
                    pending.insert(0, run)
                elif failed(p.returncode) or hangs.get(run, 0) > MOST_HANGS:
                    failures.append(run)
                regrowing.discard(run)
        if not pending and time.time() < deadline:
            regrow(args, running, threads, regrowing)
        if time.time() >= deadline and not running:
            break
    return failures
