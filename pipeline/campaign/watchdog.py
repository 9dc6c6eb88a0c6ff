"""A segment's watch on its simulation: one that for SILENT seconds has written nothing (no progress
line, no series row) and used almost no CPU while not stopped (SIGSTOP, as for `make bench`) is
hung: a team of threads asleep in a wait that missed its wake-up (docs/reliability.md), which no
SIGTERM reaches. The watchdog kills it (SIGKILL); its checkpoint stays valid, and the run resumes
from it to the same bytes."""
import os
import signal
import time

TICK = os.sysconf("SC_CLK_TCK")
SILENT = 600.0  #: seconds without output or CPU before a run is called hung (progress lines come every 60)
IDLE_CPU = 0.05  #: below this share of a core over the silence, the simulation is not computing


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

    def __init__(self, step_pid, files, silent=SILENT):
        self.step_pid, self.files, self.silent = step_pid, files, silent
        self.killed = None  # what was seen, once it killed the simulation
        self._restart(None)

    def _sizes(self):
        return [os.path.getsize(p) if os.path.exists(p) else -1 for p in self.files]

    def _restart(self, cpu):
        self.since, self.sizes, self.cpu = time.time(), self._sizes(), cpu

    def check(self):
        """True when it has just killed a hung simulation."""
        sim = child_of(self.step_pid)
        stat = process_stat(sim) if sim else None
        if stat is None or stat[0] in "Tt" or self._sizes() != self.sizes or self.cpu is None:
            self._restart(stat[1] if stat else None)  # not started, stopped on purpose, or writing
            return False
        quiet = time.time() - self.since
        if quiet < self.silent:
            return False
        if stat[1] - self.cpu > IDLE_CPU * quiet:
            self._restart(stat[1])  # silent but computing: a long stretch between two outputs
            return False
        os.kill(sim, signal.SIGKILL)
        self.killed = f"no output and {stat[1] - self.cpu:.2f} s of CPU in {quiet:.0f} s"
        return True
