#!/usr/bin/python3
"""make audit's replays kept and recorded (pipeline/provenance/audit_committed.py --keep, committed.py
record-replays; issue 40): a committed run made "from a dirty tree" (a smoke channel run of 40 time units,
its simulate event logged dirty) is replayed with --keep and stopped by SIGTERM part-way; the next audit
with the same --keep resumes it from its checkpoint to a match. Its report, recorded with record-replays,
lets an audit that does not replay it say that a replay matched these very files, and settles the
dirty-tree run; once a committed file changes, the record no longer settles it. Reports outside the
results, or with no match, are refused. Run by CTest: audit_replay_check.py BUILD_DIR."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from pipeline.provenance import committed
from pipeline.provenance.single_precision import write_single_precision

build = os.path.abspath(sys.argv[1])
root = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

scratch = tempfile.mkdtemp(prefix="audit-replay-")
results, kept = os.path.join(scratch, "results", "smoke"), os.path.join(scratch, "kept")
run = os.path.join(results, "long")
subprocess.run([os.path.join(build, "bin", "flatchute-sim"), "--config", os.path.join(root, "data", "runs", "smoke", "a15.toml"),
                "--set", "run.duration=40", "--set", "run.stop_when_averaged=false", "--out", run, "--quiet", "--threads", "1"], check=True)
shutil.rmtree(os.path.join(run, "snapshots"), ignore_errors=True)
for name in os.listdir(run):
    if name.startswith("checkpoint") or name.startswith("snapshots"):
        os.remove(os.path.join(run, name))
# Committed as a campaign commits it: the averages in single precision.
write_single_precision(os.path.join(run, "averages.h5"), os.path.join(run, "averages.single.h5"))
os.replace(os.path.join(run, "averages.single.h5"), os.path.join(run, "averages.h5"))
rows = sum(1 for line in open(os.path.join(run, "series.csv")) if line[:1].isdigit())
outputs = {os.path.join("/elsewhere", f): committed.sha256(os.path.join(run, f)) for f in os.listdir(run)}
with open(os.path.join(run, "events.jsonl"), "w") as f:
    f.write(json.dumps({"step": "simulate:long", "build": {"code_commit": "abcdef0123", "code_dirty": "true"},
                        "outputs": outputs}) + "\n")


def audit(*options, report=None):
    command = [sys.executable, "-m", "pipeline.provenance.audit_committed", "--preset", "smoke", "--build", build,
               "--results", results, "--no-figures", "--threads", "1", *options] + (["--report", report] if report else [])
    return subprocess.Popen(command, cwd=root, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


# Stopped part-way: SIGTERM once the replay has written some series rows.
stopped = audit("--replay", "long", "--keep", kept)
kept_run = os.path.join(kept, "engine-version-1", "long")  # kept by engine
series = os.path.join(kept_run, "series.csv")
deadline = time.time() + 120
while time.time() < deadline and not (os.path.exists(series) and sum(1 for line in open(series) if line[:1].isdigit()) > 20):
    time.sleep(0.01)
stopped.send_signal(signal.SIGTERM)
out, err = stopped.communicate()
assert "| long | abcdef01 (dirty) | today’s (version 1) | not replayed | stopped by a signal" in out, out[-3000:] + err[-2000:]
assert os.path.exists(os.path.join(kept_run, "checkpoint.h5")), os.listdir(kept_run)
assert "| long | simulate | no |" in out and "not settled: long" in out, out[-2000:]
snapshot_made = os.stat(os.path.join(kept_run, "snapshots", "snap_000000.h5")).st_mtime_ns
rows_when_stopped = sum(1 for line in open(series) if line[:1].isdigit())
assert 20 < rows_when_stopped < rows, (rows_when_stopped, rows)  # it was stopped part-way

# Resumed from its checkpoint by the next audit with the same --keep, to the committed bytes.
report = os.path.join(results, "audit-long.md")
resumed = audit("--replay", "long", "--keep", kept, report=report)
out, err = resumed.communicate()
assert resumed.returncode == 0, out[-3000:] + err[-2000:]
assert f"| long | abcdef01 (dirty) | today’s (version 1) | match | {rows} series rows the same" in out, out[-3000:]
assert "| long | simulate | yes | this audit's replay |" in out, out[-2000:]
first_snapshot = os.path.join(kept_run, "snapshots", "snap_000000.h5")
assert os.stat(first_snapshot).st_mtime_ns == snapshot_made, "the replay was made again from t = 0, not resumed"
print(f"a replay stopped by SIGTERM at row {rows_when_stopped} of {rows} resumed from its checkpoint to a match")

# Recorded: an audit that does not replay it says a replay matched these files, and the run is settled.
done = subprocess.run([sys.executable, "-m", "pipeline.provenance.committed", "record-replays", results, report],
                      cwd=root, capture_output=True, text=True)
assert done.returncode == 0 and "replay:long: match by audit-long.md" in done.stdout, done.stdout + done.stderr
later = audit("--replay", "none")
out, _ = later.communicate()
assert "| not replayed | replayed before to a match (audit-long.md: code " in out, out[-3000:]
assert "on the files committed now" in out and "| long | simulate | yes | replayed before" in out, out[-3000:]
assert "**Made from a dirty tree: 1 run, 1 settled.**" in out, out[-1000:]

# A committed file changed since: the record no longer settles the run.
with open(os.path.join(run, "series.csv"), "a") as f:
    f.write("# an edit\n")
edited = audit("--replay", "none")
out, _ = edited.communicate()
assert "but long/series.csv changed since" in out and "| long | simulate | no |" in out, out[-3000:]
print("a recorded replay settles the dirty-tree run in later audits, until one of the files it matched changes")

# Refused: a report that is not below the results, and one that replayed nothing to a match.
outside = os.path.join(scratch, "audit-long.md")
shutil.copy(report, outside)
for path, why in ((outside, "is not below"), (os.path.join(results, "none.md"), "replayed no run to a match")):
    if path.endswith("none.md"):
        open(path, "w").write(open(report).read().replace("| match |", "| MISMATCH |"))
    done = subprocess.run([sys.executable, "-m", "pipeline.provenance.committed", "record-replays", results, path],
                          cwd=root, capture_output=True, text=True)
    assert done.returncode != 0 and why in done.stderr, (path, done.stderr)
shutil.rmtree(scratch)
print("record-replays refuses a report outside the results and one with no matching replay")
