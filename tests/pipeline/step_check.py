#!/usr/bin/python3
"""pipeline/provenance/step.py's four outcomes, each as its event and what it leaves on disk: ok (outputs hashed,
marker written, the CPU seconds logged), failed (what it wrote removed, what it left untouched kept, the output directory kept
with --keep-on-failure), --no-replay logged, a
declared output missing (failed, exit 1), a verdict (--ok-status: logged ok, outputs kept, its exit status
passed on) and interrupted (exit 0 without the done file: exit 75,
outputs kept); and a stop that arrives once the command has ended is held to step.py's end (as Python
exits it restores the default handlers: a stop then killed a step already logged ok). Run by CTest."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile

STEP = ["/usr/bin/python3", "-m", "pipeline.provenance.step"]


def step(work, shell, *options):
    """The exit status and the logged event of one step whose command is `sh -c SHELL` run in WORK."""
    log = os.path.join(work, "events.jsonl")
    status = subprocess.run([*STEP, "--log", log, "--name", "t", "--binaries", work, *options,
                             "--", "sh", "-c", shell], cwd=work, capture_output=True).returncode
    with open(log) as f:
        return status, json.loads(f.readlines()[-1])


def expect(condition, what):
    if not condition:
        sys.exit(f"step.py: {what}")


def main():
    work = tempfile.mkdtemp()
    try:
        out, folder, marker, done = (os.path.join(work, n) for n in ("out.txt", "dir", "marker", "dir/finished.txt"))
        status, event = step(work, "echo x > out.txt", "--out", out, "--touch", marker)
        expect(status == 0 and event["status"] == "ok", f"a step that succeeds: {status}, {event['status']}")
        expect(list(event["outputs"]) == [out] and os.path.isfile(marker), "ok: output not hashed or no marker")
        os.remove(marker)
        status, event = step(work, "echo x > out.txt; exit 3", "--out", out, "--touch", marker)
        expect(status == 3 and event["status"] == "failed", f"a failing step: exit {status}, {event['status']}")
        expect(not os.path.exists(out) and not os.path.exists(marker), "failed: its output or marker stays")
        # A declared output the failing step did not touch (a committed table a check failed before
        # rewriting) stays; one it rewrote goes.
        for shell, stays in (("exit 2", True), ("echo y > out.txt; exit 2", False)):
            with open(out, "w") as f:
                f.write("committed\n")
            step(work, shell, "--out", out)
            expect(os.path.exists(out) == stays, f"failed `{shell}`: an output it {'left' if stays else 'wrote'} "
                                                 f"{'went' if stays else 'stays'}")
        if os.path.exists(out):
            os.remove(out)
        # The CPU seconds the command used, not its wall time: a second of sleep costs none, a second of
        # arithmetic (in a child of the command: counted too) about one.
        _, asleep = step(work, "sleep 1")
        _, busy = step(work, "/usr/bin/python3 -c 'import time; t = time.process_time()\nwhile time.process_time() - t < 1: pass'")
        expect(asleep["cpu_seconds"] < 0.3 and busy["cpu_seconds"] > 0.9,
               f"cpu_seconds logged {asleep['cpu_seconds']} for a second's sleep, {busy['cpu_seconds']} for a second's work")
        status, event = step(work, "echo x > out.txt", "--out", out, "--no-replay", "a measurement")
        expect(event.get("not_replayed") == "a measurement", f"--no-replay not logged: {event.get('not_replayed')}")
        status, event = step(work, "echo x > out.txt; exit 1", "--out", out, "--ok-status", "1", "--touch", marker)
        expect(status == 1 and event["status"] == "ok" and event["exit_status"] == 1 and os.path.isfile(out) and
               os.path.isfile(marker), f"a verdict (--ok-status 1): exit {status}, {event['status']}, output kept "
                                       f"{os.path.isfile(out)}")
        os.remove(marker), os.remove(out)
        status, event = step(work, "true", "--out", out)
        expect(status == 1 and "declared outputs missing" in event.get("error", ""), "a missing output is not failed")
        for keep, kept in ((["--keep-on-failure"], True), ([], False)):
            os.makedirs(folder, exist_ok=True)
            status, event = step(work, "echo c > dir/checkpoint; exit 2", "--out-dir", folder, *keep)
            expect(status == 2 and os.path.isdir(folder) == kept, f"failed with {keep}: directory kept {not kept}")
        os.makedirs(folder)
        status, event = step(work, "echo c > dir/checkpoint", "--out-dir", folder, "--done-file", done, "--touch", marker)
        expect(status == 75 and event["status"] == "interrupted", f"no done file: exit {status}, {event['status']}")
        expect(os.path.isfile(os.path.join(folder, "checkpoint")) and not os.path.exists(marker),
               "interrupted: its checkpoint went or a marker was written")
        # The command done, step.py hashing its outputs (held on a FIFO): SIGTERM is blocked, pending.
        shutil.rmtree(folder)
        os.makedirs(folder)
        os.mkfifo(os.path.join(folder, "fifo"))
        log = os.path.join(work, "events.jsonl")
        p = subprocess.Popen([*STEP, "--log", log, "--name", "t", "--binaries", work, "--out-dir",
                              folder, "--done-file", done, "--", "sh", "-c", "echo d > dir/finished.txt"], cwd=work)
        with open(os.path.join(folder, "fifo"), "w") as fifo:  # opens once step.py reads it: the command has ended
            p.send_signal(signal.SIGTERM)
            status = dict(line.split(":\t") for line in open(f"/proc/{p.pid}/status").read().splitlines() if ":\t" in line)
            term = 1 << (signal.SIGTERM - 1)
            expect(int(status["SigBlk"], 16) & term and (int(status["SigPnd"], 16) | int(status["ShdPnd"], 16)) & term,
                   f"a stop after the command ended is not held: SigBlk {status['SigBlk']}, ShdPnd {status['ShdPnd']}")
            fifo.write("x")
        expect(p.wait() == 0 and json.loads(open(log).readlines()[-1])["status"] == "ok",
               f"a step stopped after its command ended: exit {p.returncode}")
        print("step.py: ok, failed, missing output and interrupted each logged and left as they should be; a stop "
              "after the command ended held to the end")
    finally:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
