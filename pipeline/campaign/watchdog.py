"""A segment's watch on its simulation: one that for SILENT seconds has written nothing (no progress
line, no series row), is using almost no CPU (over the last RECENT seconds) and is not stopped (SIGSTOP,
as for `make bench`) is hung: a team of threads asleep in a wait that missed its wake-up
(docs/reliability.md), which no SIGTERM reaches. The watchdog kills it (SIGKILL); its checkpoint stays
valid, and the run resumes from it to the same bytes."""
import collections
import os
import signal
import time

TICK = os.sysconf("SC_CLK_TCK")
SILENT = 600.0  #: seconds without output or CPU before a run is called hung (progress lines come every 60)
IDLE_CPU = 0.05  #: below this share of a core over the last RECENT seconds, the simulation is not computing
# Judged over the last minute, not the whole silence: threads that spin a while before they fall asleep
# in their missed wait (the builds before the doorbell) would otherwise count as computing for one more
# SILENT (measured: a 600 s silence whose first part had spun, killed after 1,200 s).
RECENT = 60.0


def process_stat(pid):
    """(state, CPU seconds) of process `pid` from /proc, or None once it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return fields[0], (int(fields[11]) + int(fields[12])) / TICK


def child_of(pid):
    """The first process whose parent is `pid` (step.py's simulation), or None."""
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                with open(f"/proc/{name}/stat") as f:
                    if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                        return int(name)
            except (OSError, IndexError, ValueError):
                continue
    return None


class Watchdog:
    """Watches the simulation that step.py (process `step_pid`) runs, by the sizes of `files` (its log,
    its series) and its CPU time; `check()` kills it once hung and says so."""

    def __init__(self, step_pid, files, silent=SILENT, recent=RECENT):
        self.step_pid, self.files, self.silent, self.recent = step_pid, files, silent, recent
        self.killed = None  # what was seen, once it killed the simulation
        self._restart(None)

    def _sizes(self):
        return [os.path.getsize(p) if os.path.exists(p) else -1 for p in self.files]

    def _restart(self, cpu):
        self.since, self.sizes = time.time(), self._sizes()
        # (time, CPU seconds) of the checks since: the first one the newest at least `recent` old
        self.samples = collections.deque([] if cpu is None else [(self.since, cpu)])

    def check(self):
        """True when it has just killed a hung simulation."""
        sim = child_of(self.step_pid)
        stat = process_stat(sim) if sim else None
        if stat is None or stat[0] in "Tt" or self._sizes() != self.sizes or not self.samples:
            self._restart(stat[1] if stat else None)  # not started, stopped on purpose, or writing
            return False
        now = time.time()
        self.samples.append((now, stat[1]))
        while len(self.samples) > 1 and now - self.samples[1][0] >= self.recent:
            self.samples.popleft()
        quiet = now - self.since
        if quiet < self.silent:
            return False
        then, cpu = self.samples[0]
        if stat[1] - cpu > IDLE_CPU * max(now - then, 1e-9):
            return False  # silent but computing: a long stretch between two outputs
        os.kill(sim, signal.SIGKILL)
        self.killed = f"no output and {stat[1] - cpu:.2f} s of CPU in the last {now - then:.0f} s of {quiet:.0f} s silent"
        return True
