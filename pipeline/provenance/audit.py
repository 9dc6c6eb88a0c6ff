#!/usr/bin/python3
"""Check the files the event log names against their logged SHA-256, then replay the logged events
from a clean build and check every output's SHA-256 again.

First, every output of the latest successful event of each step must be on disk with the logged
SHA-256 (an edited table, a damaged figure or snapshot is named); `--verify-only` (make verify) stops
there.

The code is built afresh in BUILD/audit-build; every successful event of the log (the latest event of
each step) is re-run in log order with `BUILD/bin/` mapped to the fresh binaries and every other path
under `BUILD/` mapped to `BUILD/audit/`, so nothing of the original run is touched or reused. Prints
one row per event (match / MISMATCH / missing) and exits 1 on any mismatch. A step that read the log
itself (make crate) is run on the log as it read it: the first lines, whose SHA-256 its event names. A
step logged with --no-replay (a benchmark's timings, an audit's own report) is listed, not run, with why.
"""
import argparse
import contextlib
import hashlib
import os
import shutil
import signal
import subprocess
import sys

from pipeline.provenance.event_log import latest_successful, sha256

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--log", required=True)
ap.add_argument("--build", default="build")
ap.add_argument("--work", help="where the runs and results are (make's WORK; default: --build)")
ap.add_argument("--verify-only", action="store_true", help="only check the files on disk against the log")
ap.add_argument("--prebuilt", metavar="DIR", help="replay with DIR/bin's programs instead of building the code afresh "
                                                  "(a test's: its programs are the ones under test)")
args = ap.parse_args()


def stop(number, frame):
    raise SystemExit(f"audit stopped by {signal.Signals(number).name}; rerun `make audit` to start again")


for sig in (signal.SIGINT, signal.SIGTERM):
    signal.signal(sig, stop)


def run(command, check=False, **kwargs):
    """subprocess.run in a process group of its own, so that a stopped audit takes down everything it
    started (cmake's compilers, a replayed simulation) rather than leaving it to run on."""
    child = subprocess.Popen(command, start_new_session=True, **kwargs)
    try:
        _, err = child.communicate()
    except BaseException:
        os.killpg(child.pid, signal.SIGKILL)
        child.wait()
        raise
    if check and child.returncode != 0:
        raise subprocess.CalledProcessError(child.returncode, command)
    return subprocess.CompletedProcess(command, child.returncode, None, err)


if not os.path.exists(args.log):
    sys.exit(f"error: no event log {args.log}: run `make figures` with the same PRESET first")
build = args.build.rstrip("/")
work = (args.work or build).rstrip("/")
fresh, replay = args.prebuilt or f"{build}/audit-build", f"{build}/audit"

chosen = latest_successful(args.log)
if not chosen:
    sys.exit(f"error: {args.log} holds no successful event")

# A file two steps wrote (figures-so-far's figures, then a campaign commit's) is the later one's.
last_written = {p: (e, digest) for e in chosen for p, digest in e["outputs"].items()}
on_disk = []
for p, (e, digest) in last_written.items():
    if not os.path.exists(p):
        on_disk.append(f"{e['step']} (event {e['id']}): {p} is missing")
    elif sha256(p) != digest:
        on_disk.append(f"{e['step']} (event {e['id']}): {p} differs from the logged SHA-256")
files = len(last_written)
print(f"files on disk: {files - len(on_disk)} of {files} named by {args.log} as logged")
for line in on_disk:
    print(f"  {line}")
if args.verify_only:
    sys.exit(1 if on_disk else 0)

shutil.rmtree(replay, ignore_errors=True)
if not args.prebuilt and any("not_replayed" not in e for e in chosen):
    print(f"building the code afresh in {fresh} ...", flush=True)
    shutil.rmtree(fresh, ignore_errors=True)
    run(["cmake", "-S", ".", "-B", fresh, "-DCMAKE_BUILD_TYPE=Release"], check=True, stdout=subprocess.DEVNULL)
    run(["cmake", "--build", fresh, "-j", str(os.cpu_count() or 2), "--target", "flatchute-sim",
         "flatchute-analyze", "flatchute-fit"], check=True, stdout=subprocess.DEVNULL)


def remap(path):
    if path.startswith(f"{build}/bin/"):
        return f"{fresh}/bin/" + path[len(build) + 5:]
    if path.startswith(f"{work}/"):
        return f"{replay}/" + path[len(work) + 1:]
    return path


def log_as_read(e):
    """Where a step that read the log (its input) reads it in the replay: the log's first lines, as many as
    give the SHA-256 its event logged. False when no prefix does (the log was rewritten since)."""
    if args.log not in e["inputs"]:
        return True
    with open(args.log, "rb") as f:
        lines = f.readlines()
    for n in range(len(lines), -1, -1):
        if hashlib.sha256(b"".join(lines[:n])).hexdigest() == e["inputs"][args.log]:
            os.makedirs(os.path.dirname(remap(args.log)) or ".", exist_ok=True)
            with open(remap(args.log), "wb") as f:
                f.writelines(lines[:n])
            return True
    return False


def replay_event(e):
    """The problems of one event run again (none: it reproduced every output bit for bit)."""
    if not log_as_read(e):
        return [f"no first lines of {args.log} have the SHA-256 this step read: the log was rewritten"]
    dirs = [d for d in e.get("output_dirs", []) if remap(d) == d]
    in_place = dirs + [p for p in e["outputs"] if remap(p) == p and not any(p.startswith(d + "/") for d in dirs)]
    with kept_as_found(in_place):
        for d in e.get("output_dirs", []):
            shutil.rmtree(remap(d), ignore_errors=True)
        for p in e["outputs"]:
            os.makedirs(os.path.dirname(remap(p)) or ".", exist_ok=True)
        return compare(e, run([remap(a) for a in e["command"]], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE, text=True))


@contextlib.contextmanager
def kept_as_found(paths):
    """Outputs a step writes in the repository (a committed check table, figures), not under BUILD or
    WORK: saved before it runs again and put back after, so that the audit leaves them as it found them."""
    saved = os.path.join(replay, "as-found")
    shutil.rmtree(saved, ignore_errors=True)
    for i, p in enumerate(paths):
        if os.path.isdir(p):
            shutil.copytree(p, os.path.join(saved, str(i)), symlinks=True)
        elif os.path.isfile(p):
            os.makedirs(saved, exist_ok=True)
            shutil.copy2(p, os.path.join(saved, str(i)))
    try:
        yield
    finally:
        for i, p in reversed(list(enumerate(paths))):
            copy = os.path.join(saved, str(i))
            if os.path.isdir(p):
                shutil.rmtree(p)
            elif os.path.isfile(p):
                os.remove(p)
            if os.path.isdir(copy):
                shutil.copytree(copy, p, symlinks=True)
            elif os.path.isfile(copy):
                shutil.copy2(copy, p)


def compare(e, status):
    """The problems of a step run again against its event: exit status, each output's SHA-256."""
    bad = []
    if status.returncode != e.get("exit_status", 0):  # a verdict such as check_published's 1 is logged as it was
        bad.append(f"exit status {status.returncode} (logged {e.get('exit_status', 0)}): {status.stderr.strip()[-200:]}")
    for p, digest in e["outputs"].items():
        q = remap(p)
        if not os.path.exists(q):
            bad.append(f"missing {p}")
        elif sha256(q) != digest:
            bad.append(f"differs {p}")
    return bad


env = dict(os.environ, SOURCE_DATE_EPOCH="0")
results = []
for e in chosen:
    if "not_replayed" in e:
        results.append((e["id"], e["step"], len(e["outputs"]), f"not replayed: {e['not_replayed']}", []))
        continue
    bad = replay_event(e)
    results.append((e["id"], e["step"], len(e["outputs"]), "match" if not bad else "MISMATCH", bad))

width = max(len(r[1]) for r in results)
print(f"{'event':>5}  {'step':{width}}  {'outputs':>7}  result")
for eid, step, n, verdict, bad in results:
    print(f"{eid:>5}  {step:{width}}  {n:>7}  {verdict}")
    for b in bad[:5]:
        print(f"{'':>5}  {'':{width}}  {'':>7}    {b}")
mismatches = sum(1 for r in results if r[3] == "MISMATCH")
skipped = sum(1 for r in results if r[3].startswith("not replayed"))
print(f"\naudit of {args.log}: {len(results) - mismatches - skipped} of {len(results) - skipped} events reproduced bit for "
      f"bit" + (f"; {skipped} not replayed (above)" if skipped else ""))
if on_disk:
    print(f"{len(on_disk)} files on disk differ from the log (above)")
sys.exit(1 if mismatches or on_disk else 0)
