#!/usr/bin/python3
"""A stop while a "settled" start is still settling (issue 39's campaign deadlines; minutes on the paper's
channel): flatchute-sim ends within a look at the pile (0.5 time units), exit 0, having written nothing,
where it used to settle to the end before it heard the signal; started again it runs from the start.
Run by CTest: settling_stop_check.py BUILD_DIR."""
import os
import shutil
import signal
import subprocess
import sys
import time

build = os.path.abspath(sys.argv[1])
work = os.path.join(build, "test-scratch", "settling-stop")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
run = os.path.join(work, "run")
cmd = [os.path.join(build, "bin", "flatchute-sim"), "--set", "geometry.length=20", "--set", "geometry.width=20",
       "--set", 'initial.kind="settled"', "--set", "geometry.angle_deg=10", "--set", "run.duration=1",
       "--set", "output.snapshot_every=1", "--threads", "1", "--out", run]
child = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
assert "settling the drop" in child.stderr.readline()
time.sleep(1.5)
asked = time.monotonic()
child.send_signal(signal.SIGTERM)
rest = child.stderr.read()
child.wait(timeout=60)
took = time.monotonic() - asked
assert child.returncode == 0, (child.returncode, rest)
assert "stopped while settling the initial pile" in rest, rest
assert took < 10, f"the stop took {took:.1f} s"
assert not os.path.exists(run), os.listdir(run)
again = subprocess.run(cmd + ["--quiet"], capture_output=True, text=True)
assert again.returncode == 0 and os.path.exists(os.path.join(run, "finished.txt")), again.stderr[-2000:]
print(f"a stop while settling: exit 0 after {took:.2f} s, nothing written; started again, the run completes")
