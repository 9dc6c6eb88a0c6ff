#!/usr/bin/python3
"""The local campaign's schedule (pipeline/campaign, `run` on this machine) with stand-in segments
that only wait out their run's seconds: runs start on one thread each while others wait; once none
waits, the slot a finished run frees goes to the run still going, stopped (exit 75) and started again
on two threads from where it stopped; at the deadline every segment is stopped and none started again.
Run by CTest."""
import argparse
import os
import sys
import tempfile
import time

from pipeline import ROOT
from pipeline.campaign import cost, local
from pipeline.results import thread_seconds

# A run's stand-in: it works until its seconds are spent (over all its segments, kept in a file) or until
# SIGTERM (started with it blocked, as every segment is), and exits as a simulation does: 0 finished,
# 75 stopped to be resumed.
SEGMENT = """
import os, signal, sys, time
need, path, until = float(sys.argv[1]), sys.argv[2], float(sys.argv[3])
spent = float(open(path).read()) if os.path.exists(path) else 0.0
stop = []
signal.signal(signal.SIGTERM, lambda *a: stop.append(1))
signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})  # as a segment does, its handler in place
start = time.time()
while spent + time.time() - start < min(need, until) and not stop:
    time.sleep(0.02)
spent += time.time() - start
open(path, "w").write(str(spent))
os.makedirs(path + ".dir", exist_ok=True)  # its series: one row, the time simulated (1 s = 1 time unit)
open(os.path.join(path + ".dir", "series.csv"), "w").write(f"1,{spent}\\n")
sys.exit(0 if spent >= need else 75)
"""


class StandInPreset:
    def __init__(self, work, runs):
        self.name, self.runs, self.work = "schedule", list(runs), work

    def run_dir(self, run):
        return os.path.join(self.work, run + ".dir")

    def done(self, run):
        return False


def schedule(seconds, hours, segment_time=None, ends=None):
    """The segments started, as (run, threads), and the runs analysed, for runs needing `seconds`
    (a second of a stand-in segment is a time unit of its series); `ends`: each start's segment end."""
    work = tempfile.mkdtemp()
    started, analysed = [], []

    def segment_command(args, run, resubmit=None, threads=1, until=None):
        started.append((run, threads))
        if ends is not None:
            ends.append((run, until))
        return ["/usr/bin/python3", "-c", SEGMENT, str(seconds[run]), os.path.join(work, run), repr(until or 1e9)]

    local.segment_command, local.analyse = segment_command, lambda preset, run: analysed.append(run)
    args = argparse.Namespace(hours=hours, jobs=2, progress_every=3600, groups=None, order="preset",
                              segment_time=segment_time)
    local.run_here(args, StandInPreset(work, seconds))
    return started, analysed, work


def expect(condition, what):
    if not condition:
        sys.exit(f"campaign schedule: {what}")


def main():
    began = time.time()
    started, analysed, _ = schedule({"short": 1, "long": 5}, hours=1)
    expect(started == [("short", 1), ("long", 1), ("long", 2)],
           f"the slot `short` freed did not go to `long` on 2 threads: {started}")
    expect(sorted(analysed) == ["long", "short"], f"not every finished run analysed: {analysed}")
    expect(time.time() - began < 30, "the campaign did not end once its runs were done")
    # A deadline 4 s on: `long` stopped there, once, and not started again.
    started, analysed, _ = schedule({"short": 1, "long": 60}, hours=4 / 3600)
    expect(started == [("short", 1), ("long", 1), ("long", 2)], f"before the deadline: {started}")
    expect(analysed == ["short"], f"a run stopped by the deadline was analysed: {analysed}")
    # Segments of 3 time units: `long` stopped at 1 to resume on 2 threads goes on to 3, its segment's end,
    # not 3 more (a regrown segment ran to 4: the smoke campaign's test saw a run finish in its first segment).
    ends = []
    started, analysed, work = schedule({"short": 1, "long": 6}, hours=1, segment_time=3, ends=ends)
    spent = float(open(os.path.join(work, "long")).read())
    expect(started == [("short", 1), ("long", 1), ("long", 2)], f"with segments: {started}")
    expect([u for r, u in ends if r == "long"] == [3, 3] and 2.9 < spent < 3.4 and analysed == ["short"],
           f"a regrown segment did not end at its own end: ends {ends}, long simulated {spent:.2f}")
    # The cost model schedules the same way (make campaign-estimate's makespan): runs of 1, 1 and 4 h on 2
    # cores, longest first, end at 2 h but for the 4-h run's last 2 h, which the freed core speeds up by
    # SECOND_THREAD; in the given order the 4-h run starts at 1 h, alone, on both cores.
    longest, in_order = cost.makespan([1, 1, 4], 2)
    expect(abs(longest - (2 + 2 / cost.SECOND_THREAD)) < 1e-9, f"estimated makespan {longest}")
    expect(abs(in_order - (1 + 4 / cost.SECOND_THREAD)) < 1e-9, f"in preset order {in_order}")
    # What the model can know, when its estimate is checked against a campaign (MEASURED=1): a run in its
    # analog's regime and branch; a slow layered flow beside a fast one, or a pile at rest beside a flow, is not.
    analog = cost.Reference(os.path.join(ROOT, "data", "results", "paper", "a16"))
    flowing = dict(analog.summary)
    expect(cost.same_branch(flowing, analog), "a run is not in its own regime and branch")
    slow = dict(flowing, kinetic_energy=(0.1 * flowing["kinetic_energy"][0], 0.0, ""))
    rest = dict(flowing, regime=(0.0, 0.0, "stopped"))
    expect(not cost.same_branch(slow, analog) and not cost.same_branch(rest, analog), "another branch taken as the same")
    # A run's hours are one thread's: an analog that ran on two threads (holdup20_a17, its cost.csv's
    # core_seconds twice its wall_seconds) is taken at its speed per second of one thread, so the run predicted
    # from it alone takes its core-hours (the makespan gives it a second thread), not its wall hours; a one-thread
    # analog (a16) its wall hours (to within the grains the model counts: H̃ L W over a grain's volume).
    for name in ("holdup20_a17", "a16"):
        ref = cost.Reference(os.path.join(ROOT, "data", "results", "paper", name))
        hours = cost.predict(ref.config, [ref])[3]
        thread_hours = thread_seconds(ref.cost) / 3600
        expect(abs(hours - thread_hours) < 0.01 * thread_hours, f"{name}: {hours:.3f} h predicted from itself, "
               f"{thread_hours:.3f} hours of one thread measured ({ref.cost['wall_seconds'] / 3600:.3f} h of wall time)")
    print("campaign schedule: a freed slot goes to the run still going (2 threads), the deadline stops all; the cost "
          "model's makespan schedules the same way, on run-hours of one thread; a run in another regime or branch "
          "than its analog's is told apart")


if __name__ == "__main__":
    main()
