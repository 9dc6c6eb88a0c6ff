#!/usr/bin/python3
"""make compare-lammps's jobs (pipeline/comparison/runner.py): while a job runs a comparison run, another
job's start leaves it alone (no process, named as left to the other); the lock lives with the
simulation it was passed to, so a killed job's LAMMPS still holds it; once that ends the run can be
taken again. And `--nice` puts a simulation's session (its autogroup, or the process without them) at
that CPU priority. Run by CTest."""
import os
import subprocess
import sys
import tempfile

from pipeline.comparison import runner as compare_lammps


def expect(condition, what):
    if not condition:
        sys.exit(f"compare jobs: {what}")


def main():
    compare_lammps.WORK = tempfile.mkdtemp()
    job = {"name": "a16-settled-s9-lammps", "product": os.path.join(compare_lammps.WORK, "none.csv"),
           "out": os.path.join(compare_lammps.WORK, "a16-settled-s9-lammps")}
    held = compare_lammps.claim(job["name"])
    expect(held is not None, "a free run could not be claimed")
    expect(compare_lammps.start(job) is None and compare_lammps.SKIPPED == [job["name"]],
           "a run held by another job was started again")
    # A simulation the lock was passed to holds it after the job lets go (or is killed).
    child = subprocess.Popen(["sleep", "30"], pass_fds=(held.fileno(),))
    held.close()
    expect(compare_lammps.claim(job["name"]) is None, "the lock went with the job, not with its simulation")
    child.kill(), child.wait()
    again = compare_lammps.claim(job["name"])
    expect(again is not None, "the run could not be taken again once its simulation ended")
    sleeper = subprocess.Popen(["sleep", "30"], start_new_session=True)
    compare_lammps.lower_priority(sleeper.pid, 7)
    group = f"/proc/{sleeper.pid}/autogroup"
    nice = int(open(group).read().split()[-1]) if os.path.exists(group) else os.getpriority(os.PRIO_PROCESS, sleeper.pid)
    sleeper.kill(), sleeper.wait()
    expect(nice == 7, f"the simulation's session is at nice {nice}, not 7")
    print("compare jobs: a run being run is left alone; the lock lives with its simulation; --nice 7 is nice 7")


if __name__ == "__main__":
    main()
