#!/usr/bin/python3
"""Committed results against the hashes their logs give (docs/reliability.md, "Committed results").

    committed.py verify data/results/PRESET [--accept-edited]
    committed.py record data/results/PRESET --step NAME --note TEXT FILE...
    committed.py adopt  data/results/PRESET [--sources RUNS_DIR]
    committed.py record-replays data/results/PRESET REPORT...

Every file a reader takes from data/results/PRESET/ (a run's tables, series and averages, a group's
fits) must be explained by a logged event that names its SHA-256:
- its run directory's events.jsonl: the simulate and analyse steps' outputs of the same name (a table
  NAME.gz by the hash of its decompressed bytes: the commit gzips tables over 2 MiB, without a
  timestamp);
- data/results/PRESET/commits.jsonl: the events of the commit's own transformations, each output by its
  path below data/results/PRESET: commit:RUN (the averages in single precision, cost.csv) and
  commit:fits-GROUP (the fits, made from the committed summaries).
`verify` names every file that no event explains and exits 1 (a file edited by hand, or damaged);
with --accept-edited it names them as warnings and exits 0, and the readers that use it mark what they
write (check_published.py's table says it was made from edited results). `record` logs files the
commit made (campaign.py calls record_event). `adopt` logs the commit-made files of runs and fits
committed by a campaign.py that logged none (before commits.jsonl): a run's averages.h5 is made again
from its full-precision source where RUNS_DIR/RUN/averages.h5 is still there and must give the same
bytes; where the source is gone, the event says it was adopted as committed, not made again.
`record-replays` logs, as an event replay:RUN of the run's own events.jsonl, each run that a committed audit report
(make audit REPLAY=RUN, AUDIT_REPORT=data/results/PRESET/audit-RUN.md) replayed from t = 0 to a match:
its input is the report and its outputs the run's committed files by their SHA-256, so that a later audit, which
does not replay the run, can say that a replay matched these very files (docs/reproducibility.md).
"""
import argparse
import datetime
import gzip
import hashlib
import json
import os
import re
import sys

COMMITS = "commits.jsonl"
# What a run directory holds that is not a result: its log, and what commits.jsonl itself is.
NOT_RESULTS = {"events.jsonl"}


def sha256(path, gunzip=False):
    h = hashlib.sha256()
    with (gzip.open(path, "rb") if gunzip else open(path, "rb")) as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read_events(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def logged_hashes(events, key):
    """{name: {sha256, ...}} of the events' outputs, each output named by key(path)."""
    found = {}
    for e in events:
        for path, digest in (e.get("outputs") or {}).items():
            found.setdefault(key(path), set()).add(digest)
    return found


def result_dirs(results):
    """The run directories (those with an events.jsonl) and the fits directories of a preset's committed
    results; none when no run directory has an events.jsonl (results made in WORK, not committed)."""
    names = sorted(n for n in os.listdir(results) if os.path.isdir(os.path.join(results, n)))
    runs = [n for n in names if os.path.exists(os.path.join(results, n, "events.jsonl"))]
    for name in names:
        if name in runs or (runs and name.startswith("fits-")):
            yield name, os.path.join(results, name)


def unexplained(results):
    """[(path, why)] of the files below `results` that readers take and that no logged event explains."""
    preset_level = logged_hashes(read_events(os.path.join(results, COMMITS)), key=lambda p: p)
    bad = []
    for name, path in result_dirs(results):
        run_level = logged_hashes(read_events(os.path.join(path, "events.jsonl")), key=os.path.basename)
        for file in sorted(os.listdir(path)):
            full = os.path.join(path, file)
            if file in NOT_RESULTS or not os.path.isfile(full):
                continue
            relative = f"{name}/{file}"
            if sha256(full) in run_level.get(file, set()) | preset_level.get(relative, set()):
                continue
            if file.endswith(".gz") and sha256(full, gunzip=True) in run_level.get(file[:-3], set()):
                continue
            logged = run_level.get(file, set()) | preset_level.get(relative, set()) or \
                (run_level.get(file[:-3], set()) if file.endswith(".gz") else set())
            bad.append((os.path.join(results, relative),
                        "its SHA-256 differs from the one its log gives (edited or damaged?)" if logged
                        else "no logged event names it"))
    return bad


def verify(results, accept_edited=False):
    """The files no event explains ([] when all are): refused (SystemExit naming them) unless
    accept_edited, when they are returned for the caller to mark its output."""
    if not os.path.isdir(results):
        return []
    bad = unexplained(results)
    if bad and not accept_edited:
        lines = "\n".join(f"  {path}: {why}" for path, why in bad)
        sys.exit(f"error: {len(bad)} committed file(s) are not the ones their logs name:\n{lines}\n"
                 f"Restore them (git checkout -- FILE), or look at the edited copy on purpose with EDITED=1 "
                 f"(make) or --accept-edited: what is made from it then says so.")
    for path, why in bad:
        print(f"warning: {path}: {why}; used anyway (--accept-edited)", file=sys.stderr)
    return [path for path, _ in bad]


def now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="milliseconds")


def record_event(results, step, outputs, inputs=None, note=None):
    """Logs in RESULTS/commits.jsonl the event of a commit step, in place of that step's earlier one: its
    outputs by their path below `results` with their SHA-256, and its inputs' (path: SHA-256)."""
    event = {"step": step, "start": now(), "status": "ok", "inputs": inputs or {},
             "outputs": {os.path.relpath(p, results): sha256(p) for p in outputs}}
    if note:
        event["note"] = note
    replace_event(os.path.join(results, COMMITS), event)


def replace_event(log, event):
    """Writes `event` into the event log `log` in place of the earlier event of its step (whole or not at all)."""
    events = [e for e in read_events(log) if e["step"] != event["step"]] + [event]
    with open(log + ".tmp", "w") as f:
        f.writelines(json.dumps(e) + "\n" for e in events)
    os.replace(log + ".tmp", log)


def adopt(results, sources=None):
    """Logs the commit-made files (averages.h5, averages.txt, cost.csv, the fits) that no event explains."""
    from pipeline.provenance.single_precision import write_single_precision
    logged = {e["step"] for e in read_events(os.path.join(results, COMMITS))}
    bad = [p for p, _ in unexplained(results)]
    for name, path in result_dirs(results):
        step = f"commit:{name}"
        made = [p for p in bad if os.path.dirname(p) == path]
        if not made or step in logged:
            continue
        if any(os.path.basename(p) not in ("averages.h5", "averages.txt", "cost.csv") for p in made) and \
                not name.startswith("fits-"):
            sys.exit(f"error: {path}: {', '.join(made)} are not files the commit makes: not adopted")
        source = os.path.join(sources, name, "averages.h5") if sources else None
        if source and os.path.exists(source) and os.path.join(path, "averages.h5") in made:
            again = os.path.join(path, "averages.h5.again")
            write_single_precision(source, again)
            same = sha256(again) == sha256(os.path.join(path, "averages.h5"))
            os.remove(again)
            if not same:
                sys.exit(f"error: {path}/averages.h5 is not the single-precision copy of {source}")
            note, inputs = f"adopted: averages.h5 made again from {source}, the same bytes", {source: sha256(source)}
        else:
            note, inputs = f"adopted {now()[:10]} as committed (made by a campaign.py that logged no event; the source is not kept here)", {}
        record_event(results, step, made, inputs=inputs, note=note)
        print(f"{step}: {len(made)} file(s) logged ({note})")


def replay_rows(report):
    """(code, machine, [(run, its log's commits, engine, detail)]) of an audit report (audit_committed.py's
    Markdown): the code and machine it ran with, and the rows of its replays that matched."""
    text = open(report).read()
    header = re.search(r"with code (\S+)\s+on (.+?)\.\n", text)
    if not header or "## 3. Replayed from t = 0" not in text:
        sys.exit(f"error: {report} is not a report of make audit (no 'Made by ... with code' line or no replays section)")
    section = text.split("## 3. Replayed from t = 0", 1)[1].split("\n## ", 1)[0]
    rows = [[c.strip() for c in line.strip().strip("|").split("|")] for line in section.splitlines()
            if line.startswith("| ") and not line.startswith("| run |")]
    return header.group(1), header.group(2), [(r[0], r[1], r[2], r[4]) for r in rows if len(r) == 5 and r[3] == "match"]


def run_files(results, run):
    """{RUN/FILE: SHA-256} of a committed run's files (its log aside)."""
    path = os.path.join(results, run)
    return {f"{run}/{f}": sha256(os.path.join(path, f)) for f in sorted(os.listdir(path))
            if f not in NOT_RESULTS and os.path.isfile(os.path.join(path, f))}


def record_replays(results, reports):
    """Logs replay:RUN for each run a committed report replayed to a match (the report below `results`).
    Every report is read and checked before anything is written."""
    found = []
    for report in reports:
        where = os.path.relpath(os.path.abspath(report), os.path.abspath(results))
        if where.startswith(".."):
            sys.exit(f"error: {report} is not below {results}: commit the report beside the results it speaks of")
        code, machine, rows = replay_rows(report)
        if not rows:
            sys.exit(f"error: {report} replayed no run to a match: nothing to record")
        missing = [run for run, *_ in rows if not os.path.isdir(os.path.join(results, run))]
        if missing:
            sys.exit(f"error: {report} names {', '.join(missing)}, which {results} does not hold")
        found += [(where, sha256(report), code, machine, row) for row in rows]
    for where, digest, code, machine, (run, commits, engine, detail) in found:
        # In the run's own log, where its provenance is read: a clean build made these very bytes again.
        event = {"step": f"replay:{run}", "start": now(), "status": "ok",
                 "build": {"code_commit": code, "code_dirty": "false"},
                 "inputs": {f"../{where}": digest}, "outputs": run_files(results, run),
                 "replay": {"report": where, "engine": engine, "machine": machine, "logged_commits": commits,
                            "result": "match", "detail": detail},
                 "note": f"replayed from t = 0 by make audit (code {code}, engine {engine}): match"}
        replace_event(os.path.join(results, run, "events.jsonl"), event)
        print(f"replay:{run}: match by {where} (code {code}, engine {engine}) recorded in {run}/events.jsonl")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    v = sub.add_parser("verify", help="every committed result against its logged SHA-256")
    v.add_argument("results", help="data/results/PRESET")
    v.add_argument("--accept-edited", action="store_true", help="warn instead of refusing (an edited copy on purpose)")
    r = sub.add_parser("record", help="log the commit's own outputs (files below RESULTS)")
    r.add_argument("results")
    r.add_argument("--step", required=True)
    r.add_argument("--note", required=True, help="what made them")
    r.add_argument("files", nargs="+")
    a = sub.add_parser("adopt", help="log the commit-made files of results committed before commits.jsonl")
    a.add_argument("results")
    a.add_argument("--sources", help="the campaign's runs directory (WORK/runs/PRESET), where full-precision averages are")
    p = sub.add_parser("record-replays", help="log the runs a committed audit report replayed to a match")
    p.add_argument("results")
    p.add_argument("reports", nargs="+", help="audit reports below RESULTS (make audit REPLAY=... AUDIT_REPORT=...)")
    args = ap.parse_args()
    if args.command == "record-replays":
        record_replays(args.results, args.reports)
    elif args.command == "adopt":
        adopt(args.results, args.sources)
    elif args.command == "verify":
        edited = verify(args.results, args.accept_edited)
        files = sum(len([f for f in os.listdir(p) if f not in NOT_RESULTS]) for _, p in result_dirs(args.results)) \
            if os.path.isdir(args.results) else 0
        print(f"{args.results}: {files - len(edited)} of {files} committed results are the ones their logs name"
              + (f"; {len(edited)} edited, used on purpose" if edited else ""))
    else:
        record_event(args.results, args.step, args.files, note=args.note)


if __name__ == "__main__":
    main()
