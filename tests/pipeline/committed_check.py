#!/usr/bin/python3
"""Edited committed results are refused by every reader (issue 41): on a copy of the quick preset's
committed results, pipeline/provenance/committed.py explains every file by a logged SHA-256; one value changed in a
run's summary.csv, or a fits table, is named and refused by committed.py and by check_published.py (no
table written); with --accept-edited they read it and the table says it was made from edited files; a
file no event names is refused too. Run by CTest."""
import os
import shutil
import subprocess
import sys
import tempfile

root = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
from pipeline.provenance import committed  # noqa: E402

results = os.path.join(tempfile.mkdtemp(), "quick")
shutil.copytree(os.path.join(root, "data", "results", "quick"), results)
assert committed.unexplained(results) == [], committed.unexplained(results)


def check_published(*extra):
    table = os.path.join(os.path.dirname(results), "check.md")
    if os.path.exists(table):
        os.remove(table)
    r = subprocess.run([sys.executable, "-m", "pipeline.report.check_published", "--results", results,
                        "--manifest", os.path.join(root, "data", "runs", "quick", "manifest.csv"),
                        "--published", os.path.join(root, "data", "published.toml"), "--markdown", table, *extra],
                       capture_output=True, text=True)
    return r, open(table).read() if os.path.exists(table) else None


summary = os.path.join(results, "a21", "summary.csv")
text = open(summary).read()
line = next(l for l in text.splitlines() if l.startswith("wall_friction,"))
value = line.split(",")[1]
with open(summary, "w") as f:
    f.write(text.replace(line, line.replace(value, str(float(value) + 0.1), 1)))
bad = committed.unexplained(results)
assert [p for p, _ in bad] == [summary] and "differs from the one its log gives" in bad[0][1], bad
refused, table = check_published()
assert refused.returncode != 0 and "a21/summary.csv" in refused.stderr and table is None, (refused.stderr, table)
accepted, table = check_published("--accept-edited")
assert "warning:" in accepted.stderr and table and "Made from 1 edited committed file(s)" in table, accepted.stderr
shutil.copy(os.path.join(root, "data", "results", "quick", "a21", "summary.csv"), summary)
with open(os.path.join(results, "fits-main", "fits.csv"), "a") as f:
    f.write("# an added line\n")
with open(os.path.join(results, "a15", "extra.csv"), "w") as f:
    f.write("x\n1\n")
named = {os.path.relpath(p, results): why for p, why in committed.unexplained(results)}
assert named == {"fits-main/fits.csv": "its SHA-256 differs from the one its log gives (edited or damaged?)",
                 "a15/extra.csv": "no logged event names it"}, named
verify = subprocess.run([sys.executable, "-m", "pipeline.provenance.committed", "verify", results],
                        capture_output=True, text=True)
assert verify.returncode == 1 and "fits-main/fits.csv" in verify.stderr and "a15/extra.csv" in verify.stderr, verify.stderr
print("committed results: a changed summary value, a changed fits table and an unlogged file are named and refused "
      "(committed.py, check_published.py); --accept-edited reads them and marks the table")
