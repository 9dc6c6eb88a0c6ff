#!/usr/bin/python3
"""make audit's replay of the local event log (pipeline/provenance/audit.py) on a log of three steps:
one that writes a file in the repository rather than under BUILD (replayed in place, and the file put
back as the audit found it, here edited after the fact: named, and left edited), one that reads the log
itself (replayed on the log's first lines, as it read them: make crate's case) and one logged
--no-replay (listed with its reason, not run). Run by CTest."""
import os
import re
import shutil
import subprocess
import sys
import tempfile

from pipeline import ROOT

PY = "/usr/bin/python3"


def step(work, name, command, *options):
    subprocess.run([PY, "-m", "pipeline.provenance.step", "--log", "build/events.jsonl", "--name", name,
                    "--binaries", "build/bin", *options, "--", *command], cwd=work, check=True,
                   capture_output=True, env=dict(os.environ, PYTHONPATH=ROOT))


def audit(work):
    p = subprocess.run([PY, "-m", "pipeline.provenance.audit", "--log", "build/events.jsonl", "--build", "build",
                        "--prebuilt", "build"], cwd=work, capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=ROOT))
    return p.returncode, p.stdout + p.stderr


def expect(condition, what, out=""):
    if not condition:
        sys.exit(f"audit.py: {what}\n{out}")


def main():
    work = tempfile.mkdtemp()
    try:
        os.makedirs(os.path.join(work, "build", "bin"))
        step(work, "in-repo", ["sh", "-c", "echo 1 > table.txt"], "--out", "table.txt")
        step(work, "reads-log", ["cp", "build/events.jsonl", "build/log-then.jsonl"], "--in", "build/events.jsonl",
             "--out", "build/log-then.jsonl")
        step(work, "timing", ["sh", "-c", "date +%N > build/t.txt"], "--out", "build/t.txt", "--no-replay", "a measurement")
        status, out = audit(work)
        expect(status == 0, f"a log that replays exits {status}", out)
        for row in (r"in-repo +1  match", r"reads-log +1  match", r"timing +1  not replayed: a measurement",
                    r"2 of 2 events reproduced bit for bit; 1 not replayed"):
            expect(re.search(row, out), f"no row '{row}'", out)
        with open(os.path.join(work, "table.txt"), "w") as f:
            f.write("edited\n")
        status, out = audit(work)
        expect(status == 1 and "table.txt differs from the logged SHA-256" in out, "an edited file not named", out)
        expect(open(os.path.join(work, "table.txt")).read() == "edited\n", "the audit did not put back what it found")
        print("audit.py: an in-place output replayed and put back, a step that read the log replayed on its first "
              "lines, a --no-replay step listed with why")
    finally:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
