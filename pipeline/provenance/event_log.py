"""The pipeline's event log (JSON Lines, append-only): its file hashes, its writer and its reader.

A plain module, with no effect on import: step.py holds stop signals from its first line, and a
tool that imported step.py for these functions (the audit, the crate) would hold them too and could
no longer be stopped with Ctrl-C.
"""
import fcntl
import hashlib
import json
import os


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def append_event(log, event):
    """Append EVENT with the next id; make -j2 runs steps side by side, hence the lock."""
    os.makedirs(os.path.dirname(log) or ".", exist_ok=True)
    with open(log, "a") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        with open(log) as r:
            event["id"] = sum(1 for _ in r) + 1
        f.write(json.dumps(event, ensure_ascii=False) + "\n")
        fcntl.flock(f, fcntl.LOCK_UN)


def latest_successful(log):
    """The latest successful event of each step, in the order they were logged."""
    latest = {}
    with open(log) as f:
        for line in f:
            e = json.loads(line)
            if e["status"] == "ok":
                latest[e["step"]] = e
    return sorted(latest.values(), key=lambda e: e["id"])
