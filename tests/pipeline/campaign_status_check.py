#!/usr/bin/python3
"""`make campaign-status` says when a run's pile is at rest, and when the simulation will call it
stopped: a real run of grains dropped on a level base (they settle within a few time units) ends
once its kinetic energy has stayed below the rest threshold for the rest interval; the
status's at_rest_since() on that run's series must put the stop where the simulation put it. And a
running run's hours left go by its speed now, read from its latest progress line.
Run by CTest: campaign_status_check.py BUILD_DIR."""
import os
import shutil
import subprocess
import sys
import types

from pipeline.campaign.preset import at_rest_since
from pipeline.campaign.status import current_speed
from pipeline.campaign.stop_rule import rest_interval

build = sys.argv[1]
work = os.path.join(build, "test-scratch", "campaign_status")
shutil.rmtree(work, ignore_errors=True)
interval, series_every = 2.0, 0.05
sets = ["geometry.length=6", "geometry.width=10", "grains.mass_holdup=2", "initial.drop_height=0.7",
        "geometry.angle_deg=0", "run.duration=40", "run.stop_when_averaged=true", "output.snapshot_every=1",
        "output.checkpoint_every=5", f"output.series_every={series_every}", "averaging.sample_every=0.1",
        "averaging.block=5", "averaging.window=25", f"averaging.steady_interval={interval}",
        "averaging.latest_start=30"]
command = [os.path.join(build, "bin", "flatchute-sim"), "--out", work, "--quiet", "--threads", "1"]
for s in sets:
    command += ["--set", s]
subprocess.run(command, check=True)
finished = open(os.path.join(work, "finished.txt")).read()
assert "the flow stopped" in finished, finished

series = os.path.join(work, "series.csv")
rows = [l.split(",") for l in open(series) if l[:1].isdigit()]
end = float(rows[-1][1])
rest = at_rest_since(series)
assert rest is not None, "the settled pile is not at rest by at_rest_since()"
# The simulation stops at its first averaging sample whose trailing rest interval holds no row above the
# threshold (the pile does not drift): one sample (0.1) after rest + interval at the most.
rest_for = rest_interval(interval)
assert rest + rest_for - series_every <= end <= rest + rest_for + 0.1 + 1e-9, (rest, rest_for, end)
assert rest_interval(200.0) == 20.0 and rest_interval(2.0) == 2.0

# A series whose energy rises again at the end is not at rest; one without rows has no answer.
moving = os.path.join(work, "moving.csv")
with open(moving, "w") as f:
    f.write(open(series).read() + f"{int(rows[-1][0]) + 1},{end + series_every},0.5,0,0,0,0\n")
assert at_rest_since(moving) is None
empty = os.path.join(work, "empty.csv")
with open(empty, "w") as f:
    f.write(open(series).readline())
assert at_rest_since(empty) is None
print(f"at rest since t = {rest:g}; the simulation called it stopped at t = {end:g} (rest interval {rest_for:g})")

# The speed now: 500 steps/s of dt = 10⁻⁴ is 180 time units an hour; a log not written for an hour is
# not a running run's.
preset = types.SimpleNamespace(sim_dir=work)
with open(os.path.join(work, "r.log"), "w") as f:
    f.write("[r] step 1000/2000 t=0.10 (50.0%) 400 steps/s ETA 3s KE=1 mgD\n"
            "[r] step 2000/4000 t=0.20 (50.0%) 500 steps/s ETA 4s KE=1 mgD contacts=9\n")
speed = current_speed(preset, "r")
assert speed is not None and abs(speed - 180) < 1e-9, speed
os.utime(os.path.join(work, "r.log"), (0, os.path.getmtime(os.path.join(work, "r.log")) - 3600))
assert current_speed(preset, "r") is None
assert current_speed(preset, "absent") is None
print("a running run's speed now from its progress line: 180 time units an hour")
