#!/usr/bin/python3
"""pipeline/step.py's four outcomes, each as its event and what it leaves on disk: ok (outputs hashed,
marker written), failed (outputs removed, or the output directory kept with --keep-on-failure), a
declared output missing (failed, exit 1) and interrupted (exit 0 without the done file: exit 75,
outputs kept). Run by CTest."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

STEP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "pipeline", "step.py")


def step(work, shell, *options):
    """The exit status and the logged event of one step whose command is `sh -c SHELL` run in WORK."""
    log = os.path.join(work, "events.jsonl")
    status = subprocess.run(["/usr/bin/python3", STEP, "--log", log, "--name", "t", "--binaries", work, *options,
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
        print("step.py: ok, failed, missing output and interrupted each logged and left as they should be")
    finally:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
