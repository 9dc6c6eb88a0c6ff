#!/usr/bin/python3
"""A campaign's watchdog (pipeline/campaign/watchdog.py): a simulation that hangs, writing nothing and
using no CPU (as a team of threads asleep in a wait that missed its wake-up did, docs/reliability.md),
is killed once silent for --silent seconds, its segment exits 76, and the next one resumes the run to
its end; in a campaign, one that hangs every time is resumed three times, then failed, not retried until
the deadline; one stopped with SIGSTOP (paused for `make bench`), or computing without output, is left
alone; one that spun a while before it fell asleep is killed after one silence, not two. On the smoke preset's periodic_y group (one run), with a
flatchute-sim that hangs at its first start(s) and is the real one after. Run by CTest: argument the
build directory."""
import os
import signal
import subprocess
import sys
import tempfile
import time

build = os.path.abspath(sys.argv[1])
root = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
from pipeline.campaign.watchdog import Watchdog, child_of  # noqa: E402


def hanging_build(hangs):
    """A build whose flatchute-sim hangs (sleeps, after a line of output) at its first `hangs` starts and
    then runs the real one; the other programs are the real ones."""
    fake = tempfile.mkdtemp()
    os.makedirs(os.path.join(fake, "bin"))
    for name in ("flatchute-analyze", "flatchute-fit", "flatchute-export"):
        os.symlink(os.path.join(build, "bin", name), os.path.join(fake, "bin", name))
    counter = os.path.join(fake, "starts")
    with open(os.path.join(fake, "bin", "flatchute-sim"), "w") as f:
        f.write(f"""#!/bin/sh
[ "$1" = --version ] && exec {build}/bin/flatchute-sim "$@"
echo x >> {counter}
if [ $(wc -l < {counter}) -le {hangs} ]; then echo 'a start that hangs'; exec sleep 600; fi
exec {build}/bin/flatchute-sim "$@"
""")
    os.chmod(os.path.join(fake, "bin", "flatchute-sim"), 0o755)
    return fake, counter


def run_campaign(binaries, work):
    return subprocess.run([sys.executable, "-m", "pipeline.campaign", "run", "--preset", "smoke", "--build", binaries,
                           "--work", work, "--data", work, "--jobs", "1", "--hours", "0.2", "--groups", "periodic_y",
                           "--silent", "3"], cwd=root, capture_output=True, text=True, timeout=900)


# A segment whose simulation hangs: killed, exit 76 (HUNG); the next segment resumes it, and it finishes.
# (Segments, not a campaign: a campaign analyses the finished run, which makes `programs` in its build.)
fake, starts = hanging_build(1)
work = tempfile.mkdtemp()
segment = [sys.executable, "-m", "pipeline.campaign", "segment", "--preset", "smoke", "--run", "pbc_a6", "--build",
           fake, "--work", work, "--data", work, "--silent", "3"]
hung = subprocess.run(segment, cwd=root, capture_output=True, text=True, timeout=300)
assert hung.returncode == 76, (hung.returncode, hung.stdout, hung.stderr)
assert "[watchdog] pbc_a6: hung (no output and" in hung.stdout and "hung, killed by the watchdog, to be resumed" in hung.stdout, hung.stdout
log = open(os.path.join(work, "runs", "smoke", "pbc_a6.log")).read()
assert "[watchdog] pbc_a6: hung" in log, log
resumed = subprocess.run(segment, cwd=root, capture_output=True, text=True, timeout=600)
assert resumed.returncode == 0, (resumed.returncode, resumed.stdout, resumed.stderr)
assert os.path.isfile(os.path.join(work, "runs", "smoke", "pbc_a6", "finished.txt")), resumed.stdout
assert len(open(starts).read().split()) == 2, open(starts).read()

# Hangs at every start: failed after its fourth start (three resumes), the campaign exits 1.
fake, starts = hanging_build(99)
always = run_campaign(fake, tempfile.mkdtemp())
assert always.returncode == 1, (always.returncode, always.stdout, always.stderr)
assert "segment(s) failed: pbc_a6" in always.stderr, always.stderr
assert len(open(starts).read().split()) == 4, open(starts).read()

# Paused (SIGSTOP) for longer than --silent: not called hung; silent and idle once resumed: killed.
parent = subprocess.Popen([sys.executable, "-c", "import subprocess; subprocess.run(['sleep', '600'])"])
for _ in range(100):
    sim = child_of(parent.pid)  # the sleep stands for step.py's simulation
    if sim:
        break
    time.sleep(0.05)
watch = Watchdog(parent.pid, [], silent=1)
os.kill(sim, signal.SIGSTOP)
for _ in range(6):
    assert not watch.check(), "a stopped simulation was called hung"
    time.sleep(0.5)
os.kill(sim, signal.SIGCONT)
for _ in range(12):
    if watch.check():
        break
    time.sleep(0.5)
assert watch.killed, "a silent, idle simulation was not called hung"
parent.wait()


def watched_child(program, silent, recent):
    """A Watchdog on a parent whose one child runs the Python `program` (it stands for the simulation)."""
    parent = subprocess.Popen([sys.executable, "-c", f"import subprocess, sys; subprocess.run([sys.executable, '-c', {program!r}])"])
    for _ in range(200):
        if child_of(parent.pid):
            break
        time.sleep(0.05)
    return parent, Watchdog(parent.pid, [], silent=silent, recent=recent)


def seconds_to_kill(watch, limit):
    started = time.time()
    while time.time() - started < limit:
        if watch.check():
            return time.time() - started
        time.sleep(0.25)
    return None


# Computing without output (a long stretch between two outputs): not called hung.
busy = "import time\nt = time.time()\nwhile time.time() - t < 5: pass"
parent, watch = watched_child(busy, silent=1, recent=1)
assert seconds_to_kill(watch, 4) is None, "a computing simulation was called hung"
parent.wait()
# Spinning for 2.5 s, then asleep (as threads that spin before they sleep in a missed wait): killed once
# silent for 3 s and idle over the last 1 s, not after a second silence (the whole silence's CPU, 2.5 s
# in 3, would have called it computing until t = 6).
spin_then_sleep = "import time\nt = time.time()\nwhile time.time() - t < 2.5: pass\ntime.sleep(600)"
parent, watch = watched_child(spin_then_sleep, silent=3, recent=1)
killed_after = seconds_to_kill(watch, 10)
assert killed_after is not None and killed_after < 5, (killed_after, watch.killed)
assert "in the last 1 s of 3 s silent" in watch.killed or "in the last 1 s of 4 s silent" in watch.killed, watch.killed
parent.wait()
print("watchdog: a hung segment killed (exit 76) and resumed to the end; an always-hanging run failed after 3 resumes; "
      "a paused one and a computing one left alone; one that spun before it slept killed after one silence")
