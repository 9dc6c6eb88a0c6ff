#!/usr/bin/python3
"""campaign-commit writes each committed directory whole or not at all (issue 41): a commit killed
(SIGKILL) while it writes a run's results leaves the committed directory as it was, and the next commit
replaces it whole. Run by CTest."""
import os
import signal
import tempfile
import time

from pipeline.campaign.commit import staged

root = tempfile.mkdtemp()
target = os.path.join(root, "a21")
os.makedirs(target)
with open(os.path.join(target, "summary.csv"), "w") as f:
    f.write("old\n")
pid = os.fork()
if pid == 0:  # a commit that is killed half-way: summary written, the rest not yet
    with staged(target) as partial:
        with open(os.path.join(partial, "summary.csv"), "w") as f:
            f.write("new\n")
        time.sleep(60)
        with open(os.path.join(partial, "events.jsonl"), "w") as f:
            f.write("{}\n")
    os._exit(0)
while not os.path.exists(os.path.join(target + ".partial", "summary.csv")):
    time.sleep(0.01)
os.kill(pid, signal.SIGKILL)
os.waitpid(pid, 0)
assert sorted(os.listdir(target)) == ["summary.csv"] and open(os.path.join(target, "summary.csv")).read() == "old\n"
with staged(target) as partial:  # the next commit, whole
    for name in ("summary.csv", "events.jsonl"):
        with open(os.path.join(partial, name), "w") as f:
            f.write("new\n")
assert sorted(os.listdir(root)) == ["a21"], os.listdir(root)
assert sorted(os.listdir(target)) == ["events.jsonl", "summary.csv"]
assert open(os.path.join(target, "summary.csv")).read() == "new\n"
print("campaign-commit: a commit killed half-way leaves the committed directory as it was; the next one replaces it whole")
