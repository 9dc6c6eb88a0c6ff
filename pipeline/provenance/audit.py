#!/usr/bin/python3
"""Check the files the event log names against their logged SHA-256, then replay the logged events
from a clean build and check every output's SHA-256 again.

First, every output of the latest successful event of each step must be on disk with the logged
SHA-256 (an edited table, a damaged figure or snapshot is named); `--verify-only` (make verify) stops
there.

The code is built afresh in BUILD/audit-build; every successful event of the log (the latest event of
each step) is re-run in log order with `BUILD/bin/` mapped to the fresh binaries and every other path
under `BUILD/` mapped to `BUILD/audit/`, so nothing of the original run is touched or reused. Prints
one row per event (match / MISMATCH / missing) and exits 1 on any mismatch.
"""
import argparse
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
fresh, replay = f"{build}/audit-build", f"{build}/audit"

chosen = latest_successful(args.log)
if not chosen:
    sys.exit(f"error: {args.log} holds no successful event")

on_disk = []
for e in chosen:
    for p, digest in e["outputs"].items():
        if not os.path.exists(p):
            on_disk.append(f"{e['step']} (event {e['id']}): {p} is missing")
        elif sha256(p) != digest:
            on_disk.append(f"{e['step']} (event {e['id']}): {p} differs from the logged SHA-256")
files = sum(len(e["outputs"]) for e in chosen)
print(f"files on disk: {files - len(on_disk)} of {files} named by {args.log} as logged")
for line in on_disk:
    print(f"  {line}")
if args.verify_only:
    sys.exit(1 if on_disk else 0)

print(f"building the code afresh in {fresh} ...", flush=True)
shutil.rmtree(fresh, ignore_errors=True)
shutil.rmtree(replay, ignore_errors=True)
run(["cmake", "-S", ".", "-B", fresh, "-DCMAKE_BUILD_TYPE=Release"], check=True, stdout=subprocess.DEVNULL)
run(["cmake", "--build", fresh, "-j", str(os.cpu_count() or 2), "--target", "flatchute-sim",
     "flatchute-analyze", "flatchute-fit"], check=True, stdout=subprocess.DEVNULL)


def remap(path):
    if path.startswith(f"{build}/bin/"):
        return f"{fresh}/bin/" + path[len(build) + 5:]
    if path.startswith(f"{work}/"):
        return f"{replay}/" + path[len(work) + 1:]
    return path


env = dict(os.environ, SOURCE_DATE_EPOCH="0")
results = []
for e in chosen:
    command = [remap(a) for a in e["command"]]
    for d in e.get("output_dirs", []):
        shutil.rmtree(remap(d), ignore_errors=True)
    for p in e["outputs"]:
        os.makedirs(os.path.dirname(remap(p)) or ".", exist_ok=True)
    status = run(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    bad = []
    if status.returncode != e.get("exit_status", 0):  # a verdict such as check_published's 1 is logged as it was
        bad.append(f"exit status {status.returncode} (logged {e.get('exit_status', 0)}): {status.stderr.strip()[-200:]}")
    for p, digest in e["outputs"].items():
        q = remap(p)
        if not os.path.exists(q):
            bad.append(f"missing {p}")
        elif sha256(q) != digest:
            bad.append(f"differs {p}")
    results.append((e["id"], e["step"], len(e["outputs"]), "match" if not bad else "MISMATCH", bad))

width = max(len(r[1]) for r in results)
print(f"{'event':>5}  {'step':{width}}  {'outputs':>7}  result")
for eid, step, n, verdict, bad in results:
    print(f"{eid:>5}  {step:{width}}  {n:>7}  {verdict}")
    for b in bad[:5]:
        print(f"{'':>5}  {'':{width}}  {'':>7}    {b}")
mismatches = sum(1 for r in results if r[3] != "match")
print(f"\naudit of {args.log}: {len(results) - mismatches} of {len(results)} events reproduced bit for bit")
if on_disk:
    print(f"{len(on_disk)} files on disk differ from the log (above)")
sys.exit(1 if mismatches or on_disk else 0)
