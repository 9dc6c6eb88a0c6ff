#!/usr/bin/python3
"""make audit on a committed campaign (pipeline/provenance/audit_committed.py, issue 40), on the paper preset's
committed results without replays: every file traced, each run's tables made again from its committed
averages to single precision, the fits, check-published.md and the figures the same; then on a copy whose fits table
and one summary value were edited: the trace names both, the re-derived fits and tables differ, exit 1; on a
copy whose run's analysis is marked as made from a dirty tree: settled by its tables made again, and whose
run's simulation is marked so with a recorded replay: settled by it until one of its files changes.
Run by CTest: audit_committed_check.py BUILD_DIR."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

from pipeline.provenance.audit_committed import cheapest
from pipeline.results import records, thread_seconds

build = os.path.abspath(sys.argv[1])
root = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
audit = [sys.executable, "-m", "pipeline.provenance.audit_committed", "--preset", "paper", "--build", build,
         "--replay", "none"]
report = os.path.join(tempfile.mkdtemp(), "audit.md")
ok = subprocess.run(audit + ["--report", report], capture_output=True, text=True, cwd=root)
text = open(report).read()
assert ok.returncode == 0 and "MISMATCH" not in text, ok.stdout[-3000:] + ok.stderr[-2000:]
for row in ("| a21/ tables | match | to single precision |", "| fits-main | match |", "| check-published.md | match |",
            "| figures/ | match | 26 PNGs the same bytes |",
            "every committed file a reader takes is one a logged event names"):
    assert row in text, (row, text)
# The runs made from a dirty tree (as many as are left: reruns from a clean build take them off): a simulation
# settled by a committed record of its replay (make record-replays) on the files committed now.
assert "## 4. Runs made from a dirty tree" in text, text[-2000:]
dirty = [r for r in text.split("## 4.")[1].splitlines() if r.startswith("| ") and not r.startswith("| run")]
assert dirty or ("No committed run's log names a step made from a dirty tree." in text
                 and "**Made from a dirty tree: no run.**" in text), text[-2000:]
for row in dirty:
    if "replayed before to a match" in row and "changed since" not in row:
        assert "| yes |" in row, row


# The default replay: the cheapest runs by their measured cost.csv times, as many as sum to 10 minutes
# of one core (a pile at rest is counted at its own, dense speed, not a flow's).
paper = os.path.join(root, "data", "results", "paper")
measured = sorted((thread_seconds(records(os.path.join(paper, r, "cost.csv"))[0]), r)
                  for r in os.listdir(paper) if os.path.exists(os.path.join(paper, r, "cost.csv")))
chosen = cheapest(paper, [r for _, r in measured])
assert chosen == [r for _, r in measured[:len(chosen)]] and chosen, (chosen, measured[:4])
assert sum(t for t, _ in measured[:len(chosen)]) <= 600 < sum(t for t, _ in measured[:len(chosen) + 1]), measured[:4]


def mark_dirty(results, run, step):
    """`run`'s STEP events (simulate, analyse) marked as made from a dirty tree, in a copy of the results."""
    log = os.path.join(results, run, "events.jsonl")
    lines = [json.loads(line) for line in open(log)]
    for e in lines:
        if e["step"].startswith(step + ":"):
            e["build"]["code_dirty"] = "true"
    open(log, "w").write("".join(json.dumps(e) + "\n" for e in lines))


def marked_copy():
    """A copy of the paper results where a21's analysis is marked dirty, and a18's simulation too, with the
    committed record of a replay that matched it (make record-replays, from its committed audit-a18.md): the
    paper campaign's dirty-tree runs are run again from clean builds, so the audit's ways of settling one are
    tested on copies."""
    copy = os.path.join(tempfile.mkdtemp(), "paper")
    shutil.copytree(os.path.join(root, "data", "results", "paper"), copy)
    mark_dirty(copy, "a21", "analyse")
    mark_dirty(copy, "a18", "simulate")
    subprocess.run([sys.executable, "-m", "pipeline.provenance.committed", "record-replays", copy,
                    os.path.join(copy, "audit-a18.md")], check=True, capture_output=True, cwd=root)
    return copy


# An analysis from a dirty tree settled by its tables made again, a simulation by its recorded replay.
done = subprocess.run(audit + ["--results", marked_copy(), "--no-figures"], capture_output=True, text=True, cwd=root)
for line in ("| a21 | analyse | yes | its tables made again here |", "| a18 | simulate | yes | replayed before to a match"):
    assert line in done.stdout, (line, done.stdout[-3000:] + done.stderr[-2000:])
copy = marked_copy()
with open(os.path.join(copy, "fits-main", "fits.csv"), "a") as f:
    f.write("an_added_row,1,0,,\n")
summary = os.path.join(copy, "a21", "summary.csv")
text = open(summary).read().replace("\nwall_friction,", "\nwall_friction,1", 1)
open(summary, "w").write(text)
with open(os.path.join(copy, "a18", "summary.csv"), "a") as f:
    f.write("# an edit\n")
bad = subprocess.run(audit + ["--results", copy, "--no-figures"], capture_output=True, text=True, cwd=root)
assert bad.returncode == 1, bad.stdout[-2000:]
for line in ("MISMATCH `fits-main/fits.csv`", "MISMATCH `a21/summary.csv`", "| fits-main | MISMATCH | differ: fits.csv |",
             "| a21/ tables | MISMATCH | differ: summary.csv |", "but a18/summary.csv changed since",
             "| a18 | simulate | no |"):
    assert line in bad.stdout, (line, bad.stdout[-3000:])
print("audit of a committed campaign: the paper preset traced and made again (tables to single precision; fits, figures and "
      "check the same); an edited fits table and summary value named by the trace and the re-derivation, exit 1")

# The engine a replay takes: the run's own engine version, logged by its simulate events (1 before they did).
import pipeline.provenance.audit_committed as a  # noqa: E402

assert a.engine_version_of(open(os.path.join(root, "sim", "core", "version.hpp")).read()) >= 1
assert a.engine_version_of("code_commit: x\nengine_version: 3\n") == 3 and a.engine_version_of("code_commit: x\n") == 1
runs = tempfile.mkdtemp()
for name, versions in (("old", [None, None]), ("two", ["1", "2"]), ("new", ["2"])):
    os.makedirs(os.path.join(runs, name))
    with open(os.path.join(runs, name, "events.jsonl"), "w") as f:
        for v in versions:
            f.write('{"step": "simulate:x", "build": {"code_commit": "abc"%s}}\n' % (f', "engine_version": "{v}"' if v else ""))
assert [a.run_engine_version(os.path.join(runs, n)) for n in ("old", "two", "new")] == [1, None, 2]
assert a.engine_commit(1) is not None and a.engine_commit(99) is None
print("a run is replayed with an engine of its own version: logged (1 before it was), several versions refused")

# The sensitivity campaign's figures, drawn by their own target (make sensitivity-figures) into the
# audit's scratch: the same bytes as committed, and a changed PNG named; its run whose averages were too
# large to commit is "not re-derived", with the reason its averages.txt gives.
sensitivity = os.path.join(root, "data", "results", "sensitivity")
scratch = tempfile.mkdtemp()
name, verdict, detail = a.rederive_figures("sensitivity", sensitivity, build, scratch)
assert verdict == "match" and detail.endswith("PNGs the same bytes"), (verdict, detail)
edited = os.path.join(tempfile.mkdtemp(), "sensitivity")
shutil.copytree(os.path.join(sensitivity, "figures"), os.path.join(edited, "figures"))
with open(os.path.join(edited, "figures", "spread.png"), "ab") as f:
    f.write(b"\0")
name, verdict, detail = a.rederive_figures("sensitivity", edited, build, tempfile.mkdtemp())
assert verdict == "MISMATCH" and "spread.png" in detail, (verdict, detail)
large = [d for d in os.listdir(sensitivity) if os.path.exists(os.path.join(sensitivity, d, "averages.txt"))]
for run in large:
    verdict, detail = a.rederive_run(os.path.join(build, "bin"), os.path.join(sensitivity, run), scratch)
    assert verdict == "not re-derived" and "averages.h5 is not committed" in detail, (run, verdict, detail)
print(f"the sensitivity figures made again by their own target (a changed PNG named); {len(large)} run(s) with averages "
      "too large to commit reported with the reason")
