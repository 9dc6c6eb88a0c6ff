#!/usr/bin/python3
"""make local-order (pipeline/report/local_order.py): a run's last snapshots through flatchute-bond-order,
one row each with its SHA-256 and the tool's numbers; a second run measured later joins the table, the
first run's rows kept; a snapshot whose hash the committed run did not log is refused, naming the file,
and nothing is written. Run by CTest: local_order_check.py BUILD_DIR."""
import csv
import hashlib
import json
import os
import shutil
import subprocess
import sys

from pipeline.results import records

build = os.path.abspath(sys.argv[1])
work = os.path.join(build, "test-scratch", "local-order")
shutil.rmtree(work, ignore_errors=True)
run = os.path.join(work, "runs", "test", "r1")
subprocess.run([os.path.join(build, "bin", "flatchute-sim"), "--set", "geometry.length=10", "--set", "geometry.width=10",
                "--set", "run.duration=1", "--set", "output.snapshot_every=0.25", "--threads", "1", "--quiet",
                "--out", run], check=True)
digest = lambda path: hashlib.sha256(open(path, "rb").read()).hexdigest()
snapshots = sorted(os.path.join(run, "snapshots", f) for f in os.listdir(os.path.join(run, "snapshots")))
committed = os.path.join(work, "results", "test", "r1")
os.makedirs(committed)
with open(os.path.join(committed, "events.jsonl"), "w") as f:
    f.write(json.dumps({"step": "simulate:r1", "outputs": {p: digest(p) for p in snapshots}}) + "\n")
out = os.path.join(work, "local-order.csv")
cmd = [sys.executable, "-m", "pipeline.report.local_order", "--build", build, "--results", os.path.join(work, "results"),
       "--out", out, "--last", "2", run]
subprocess.run(cmd, check=True)
rows = records(out)
assert [r["snapshot"] for r in rows] == [os.path.relpath(p, run) for p in snapshots[-2:]], rows
assert [r["sha256"] for r in rows] == [digest(p) for p in snapshots[-2:]]
direct = os.path.join(work, "direct.csv")
subprocess.run([os.path.join(build, "bin", "flatchute-bond-order"), *snapshots[-2:], "--out", direct], check=True,
               stdout=subprocess.DEVNULL)
for mine, tool in zip(rows, records(direct)):
    assert all(mine[k] == tool[k] for k in tool), (mine, tool)
assert all(r["preset"] == "test" and r["run"] == "r1" and r["code_commit"] for r in rows)
print(f"{len(rows)} snapshots, each with its logged SHA-256 and flatchute-bond-order's row "
      f"(crystal-like fraction {rows[-1]['crystal_fraction']})")

# A second committed run (a copy: the same snapshots, logged for it too), measured on its own later.
second = os.path.join(work, "runs", "test", "r2")
shutil.copytree(run, second)
shutil.copytree(committed, os.path.join(work, "results", "test", "r2"))
subprocess.run(cmd[:-1] + ["--last", "0", second], check=True)
both = records(out)
assert [r["snapshot"] for r in both if r["run"] == "r1"] == [r["snapshot"] for r in rows], both
assert len([r for r in both if r["run"] == "r2"]) == len(snapshots), both
print(f"a run measured later joins the table: {len(both)} rows, the first run's kept")

os.remove(out)
with open(snapshots[-1], "ab") as f:
    f.write(b"\0")
refused = subprocess.run(cmd, capture_output=True, text=True)
assert refused.returncode != 0 and snapshots[-1] in refused.stderr and "not that run's output" in refused.stderr, refused
assert not os.path.exists(out) and not os.path.exists(out + ".tmp")
print("a snapshot the run did not log: refused, named, nothing written")
