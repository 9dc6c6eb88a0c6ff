#!/usr/bin/python3
"""Run one pipeline step and append one event to the append-only JSON Lines log.

  step.py --log LOG --name NAME [--in PATH]... [--out PATH]... [--out-dir DIR]... [--config FILE]
          [--keep-on-failure] [--touch MARKER] [--done-file PATH] [--no-replay WHY] -- COMMAND ARGS...

The event records: id, step name, the exact command (argv), the resolved config and seed (--config),
the code version (git commit + dirty flag), build flags, compiler and library versions, the SHA-256 of
every input and output file, start and end time (UTC), the CPU seconds the command used (user and
system, its threads and children together: a pause or a core lent to other work costs none) and the
exit status. A failed step is logged as
failed and the outputs it wrote are removed (one it left as it was, such as a committed table a check
failed before rewriting, stays; --keep-on-failure keeps a simulation's checkpoint for --resume).
A SIGTERM or SIGINT is passed on to the command (a simulation checkpoints and exits 0); a command
that exits 0 without writing its --done-file (a simulation stopped before its end) is logged as
interrupted, keeps its outputs for --resume and makes this script exit 75 (EX_TEMPFAIL): no marker; one
whose directory another simulation holds (flatchute-sim's exit 3) is logged as in_use, left alone, exit 3.
Steps run with SOURCE_DATE_EPOCH=0 so that figures carry no creation date. --no-replay WHY marks a step
that `make audit` logs but does not run again (a benchmark's timings, an audit's own report), with why.
"""
import signal

STOPS = {signal.SIGTERM, signal.SIGINT}
signal.pthread_sigmask(signal.SIG_BLOCK, STOPS)  # first: a stop asked from here on is held, never a kill

import argparse  # noqa: E402
import datetime
import os
import subprocess
import sys
import tomllib

from pipeline import ROOT  # noqa: E402
from pipeline.provenance.event_log import append_event, sha256  # noqa: E402



def hashes(paths, dirs=()):
    out = {}
    for p in paths:
        if os.path.isfile(p):
            out[p] = sha256(p)
    for d in dirs:
        for base, _, files in os.walk(d):
            for name in sorted(files):
                p = os.path.join(base, name)
                if not name.endswith(".tmp"):
                    out[p] = sha256(p)
    return dict(sorted(out.items()))


def build_info(binary_dir):
    """Parse `flatchute-analyze --version` (code, flags, compiler, libraries) once per build."""
    exe = os.path.join(binary_dir, "flatchute-analyze")
    try:
        text = subprocess.run([exe, "--version"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return {"error": f"{exe} --version failed"}
    info = dict(line.split(": ", 1) for line in text.splitlines() if ": " in line)
    info["python"] = sys.version.split()[0]
    try:
        import matplotlib
        info["matplotlib"] = matplotlib.__version__
    except ImportError:
        pass
    return info


def now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="milliseconds")


def parse_args():
    if "--" not in sys.argv:
        sys.exit("usage: step.py --log LOG --name NAME [...] -- COMMAND ARGS...")
    split = sys.argv.index("--")
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--log", required=True)
    ap.add_argument("--name", required=True)
    ap.add_argument("--in", dest="inputs", action="append", default=[])
    ap.add_argument("--out", dest="outputs", action="append", default=[])
    ap.add_argument("--out-dir", dest="out_dirs", action="append", default=[])
    ap.add_argument("--out-prefix", dest="out_prefixes", action="append", default=[],
                    help="every file PREFIX.* written by the step is an output (a figure: .png, .pdf, .csv, .md)")
    ap.add_argument("--config", help="resolved config (TOML) to record with the event")
    ap.add_argument("--binaries", default="build/bin")
    ap.add_argument("--keep-on-failure", action="store_true")
    ap.add_argument("--touch", help="marker file written on success (the Make target of a step with an output directory)")
    ap.add_argument("--done-file", help="a file the command writes when its work is complete (flatchute-sim: finished.txt)")
    ap.add_argument("--no-replay", metavar="WHY", help="make audit does not run this step again, for this reason "
                                                         "(a measurement such as a benchmark, an audit's own verdict)")
    ap.add_argument("--ok-status", type=int, action="append", default=[0],
                    help="an exit status that is the command's verdict, not a failure (check_published.py: 1, a row "
                         "failed): logged ok with its outputs, and this script exits with it")
    args = ap.parse_args(sys.argv[1:split])
    return args, sys.argv[split + 1:]


def run(command, holds_stops):
    """The command's exit status and the CPU seconds it used. A stop asked of this step is the command's to carry out (a simulation
    checkpoints first). One asked while this script or a simulation is still starting is held (blocked)
    until the simulation has its own handlers in place (flatchute-sim unblocks the signals then); other
    commands run unblocked."""
    unblock = None if holds_stops else lambda: signal.pthread_sigmask(signal.SIG_UNBLOCK, STOPS)
    child = subprocess.Popen(command, env=dict(os.environ, SOURCE_DATE_EPOCH="0"), preexec_fn=unblock)
    for sig in STOPS:
        signal.signal(sig, lambda number, frame: child.send_signal(number))
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOPS)
    _, wait_status, usage = os.wait4(child.pid, 0)
    child.returncode = os.waitstatus_to_exitcode(wait_status)
    # Nothing is left to stop: a stop asked from here on (a campaign's deadline, a core handed over)
    # is held to the end, where it would otherwise kill this script as Python restores the default
    # handlers on exit, after the step was logged and before its exit status told the caller.
    signal.pthread_sigmask(signal.SIG_BLOCK, STOPS)
    return child.returncode, usage.ru_utime + usage.ru_stime


# flatchute-sim's exit status when the run directory is another flatchute-sim's: nothing was done.
IN_USE = 3


def outcome(args, status):
    """ok, failed, interrupted (exit 0 without the done file: a simulation stopped before its end) or
    in_use (a simulation whose directory another one holds: left alone)."""
    if status == IN_USE and args.done_file:
        return "in_use", None
    if status not in args.ok_status:
        return "failed", None
    if args.done_file and not os.path.isfile(args.done_file):
        return "interrupted", None
    missing = [p for p in args.outputs if not os.path.isfile(p)]
    return ("failed", f"declared outputs missing: {missing}") if missing else ("ok", None)


def prefixed_outputs(prefixes):
    found = []
    for prefix in prefixes:
        folder, stem = os.path.split(prefix)
        if os.path.isdir(folder or "."):
            found += sorted(os.path.join(folder, f) for f in os.listdir(folder or ".") if f.startswith(stem + "."))
    return found


def stamps(paths, dirs=()):
    """Each file's (modification time, size): what tells a file the step wrote from one it left alone."""
    files = [p for p in paths if os.path.isfile(p)]
    files += [os.path.join(base, n) for d in dirs for base, _, names in os.walk(d) for n in names]
    return {p: (os.stat(p).st_mtime_ns, os.path.getsize(p)) for p in files}


def written(args, before):
    """The declared outputs the step wrote: new files and files it rewrote (BEFORE: their stamps before it ran)."""
    after = stamps(args.outputs, [] if args.keep_on_failure else args.out_dirs)
    return [p for p, stamp in after.items() if before.get(p) != stamp]


def remove_outputs(args, before):
    """A failed step leaves nothing it wrote; what it did not touch stays, and so, with --keep-on-failure,
    do its output directories (a simulation's checkpoint)."""
    for p in written(args, before):
        os.remove(p)
    if not args.keep_on_failure:
        for d in args.out_dirs:
            for base, _, _ in sorted(os.walk(d), reverse=True):
                if not os.listdir(base):
                    os.rmdir(base)


def main():
    args, command = parse_args()
    event = {"step": args.name, "command": command, "cwd": os.path.relpath(os.getcwd(), ROOT),
             "build": build_info(args.binaries), "inputs": hashes(args.inputs), "start": now()}
    print(f"[{args.name}] {' '.join(command)}", flush=True)
    if args.done_file and os.path.exists(args.done_file):
        os.remove(args.done_file)
    before = stamps(args.outputs + prefixed_outputs(args.out_prefixes), [] if args.keep_on_failure else args.out_dirs)
    status, cpu_seconds = run(command, holds_stops=bool(args.done_file))
    event["end"] = now()
    event["cpu_seconds"] = round(cpu_seconds, 3)
    event["status"], error = outcome(args, status)
    event["exit_status"] = 1 if error else status
    if error:
        event["error"] = error
    if args.no_replay:
        event["not_replayed"] = args.no_replay
    if args.config and os.path.isfile(args.config):
        event["config"] = open(args.config).read()
        event["seed"] = tomllib.loads(event["config"]).get("run", {}).get("seed")
    args.outputs += prefixed_outputs(args.out_prefixes)
    event["outputs"] = {}
    if event["status"] == "ok":
        event["outputs"] = hashes(args.outputs, args.out_dirs)
        event["output_dirs"] = args.out_dirs
    elif event["status"] == "failed":
        remove_outputs(args, before)
    append_event(args.log, event)
    finish(args, event)


def finish(args, event):
    """The marker of a step done, or the exit status that tells Make (and the campaign) what happened."""
    if event["status"] == "ok" and args.touch:
        with open(args.touch, "w") as f:
            f.write(f"event {event['id']} of {args.log}\n")
    if event["status"] == "in_use":
        print(f"[{args.name}] left alone: another process is running it (it holds the run's lock)", file=sys.stderr)
        sys.exit(IN_USE)
    if event["status"] == "interrupted":
        print(f"[{args.name}] interrupted before its end (resumable); logged in {args.log}", file=sys.stderr)
        sys.exit(75)
    if event["status"] != "ok":
        print(f"[{args.name}] FAILED (exit status {event['exit_status']}); logged in {args.log}", file=sys.stderr)
        sys.exit(event["exit_status"] or 1)
    sys.exit(event["exit_status"])  # 0, or the command's verdict (--ok-status)


if __name__ == "__main__":
    main()
