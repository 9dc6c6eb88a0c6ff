#!/usr/bin/python3
"""A campaign's exit status says what its segments did (issue 41): a run whose directory another process
holds (its lock) is left alone, reported so and not as FAILED, and the campaign exits 0; a segment that
really failed makes the campaign exit non-zero, naming it; a SIGTERM that reaches a segment as it starts
(as the campaign's deadline, or a freed core handed to a run, can) stops it resumably, never kills it. On
the smoke preset's periodic_y group (one run), with the real flatchute-sim and with one that fails. Run by
CTest: argument the build directory."""
import fcntl
import os
import signal
import subprocess
import sys
import tempfile
import time
import types

build = os.path.abspath(sys.argv[1])
root = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
campaign = [sys.executable, "-m", "pipeline.campaign"]


def run_campaign(binaries, work):
    return subprocess.run(campaign + ["run", "--preset", "smoke", "--build", binaries, "--work", work, "--data", work,
                                      "--jobs", "1", "--hours", "0.1", "--groups", "periodic_y"],
                          cwd=root, capture_output=True, text=True, timeout=600)


# Another process holds pbc_a6's directory: the segment is left alone, exit 3; the campaign exits 0.
work = tempfile.mkdtemp()
run_dir = os.path.join(work, "runs", "smoke", "pbc_a6")
os.makedirs(run_dir)
with open(os.path.join(run_dir, ".lock"), "w") as lock:
    fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    segment = subprocess.run(campaign + ["segment", "--preset", "smoke", "--run", "pbc_a6", "--build", build,
                                         "--work", work, "--data", work], cwd=root, capture_output=True, text=True)
    assert segment.returncode == 3, (segment.returncode, segment.stdout, segment.stderr)
    assert "left alone: another campaign is running it" in segment.stdout and "FAILED" not in segment.stdout, segment.stdout
    busy = run_campaign(build, work)
    assert busy.returncode == 0, (busy.returncode, busy.stdout, busy.stderr)
    assert "left alone" in busy.stdout and "FAILED" not in busy.stdout + busy.stderr, busy.stdout + busy.stderr

# A simulation that fails: the campaign exits 1 and names the run.
fake = tempfile.mkdtemp()
os.makedirs(os.path.join(fake, "bin"))
for name in ("flatchute-sim", "flatchute-analyze"):
    path = os.path.join(fake, "bin", name)
    with open(path, "w") as f:
        f.write("#!/bin/sh\necho 'error: a simulated failure' >&2\nexit 1\n")
    os.chmod(path, 0o755)
failing = run_campaign(fake, tempfile.mkdtemp())
assert failing.returncode == 1, (failing.returncode, failing.stdout, failing.stderr)
assert "segment(s) failed: pbc_a6" in failing.stderr, failing.stderr
# A SIGTERM at once, or soon, after a segment starts: stopped (exit 75) or done (0), never killed.
from pipeline.campaign.local import start_segment  # noqa: E402
from pipeline.campaign.segment import segment_command  # noqa: E402
work = tempfile.mkdtemp()
os.makedirs(os.path.join(work, "runs", "smoke"))
args = types.SimpleNamespace(preset="smoke", build=build, work=work, data=work, segment_time=None)
for delay in (0, 0.02, 0.2, 1):
    p = start_segment(segment_command(args, "pbc_a6"))
    time.sleep(delay)
    p.send_signal(signal.SIGTERM)
    assert p.wait(timeout=300) in (0, 75), (delay, p.returncode)
print("campaign exit: a run another process holds is left alone (segment exit 3, campaign exit 0); "
      "a failed segment makes the campaign exit 1, naming it")
