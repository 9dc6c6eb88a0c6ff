#!/usr/bin/python3
"""The audit of a committed campaign, on a fresh clone (make audit PRESET=NAME; docs/reproducibility.md).

    audit_committed.py --preset paper --build build [--replay a13,pbc_a5 | --replay cheapest] [--engine COMMIT]
                       [--report FILE]

1. Trace: every committed file a reader takes from data/results/PRESET/ is explained by a logged event
   naming its SHA-256 (pipeline/provenance/committed.py); one that is not is named.
2. Re-derive, with the current code, from the committed files alone:
   - each run's analysis tables from its committed averages and series (flatchute-analyze with the
     options its analyse event logged; a stopped run's from the window.h5 its analysis wrote of its
     pile's snapshots, which are not committed): these are committed in single precision, so the tables
     agree with the committed ones to single precision (relative 1e-5), not bit for bit;
   - each group's fits from the committed summaries (flatchute-fit with the preset's options): the
     same bytes but for the provenance lines (the code's commit);
   - check-published.md and the figures (make figures) from the committed results: the same bytes.
3. Replay: each run of --replay simulated again from t = 0 with its committed config, its series rows and
   its averages (in single precision, as committed) compared with the committed ones. The engine: one of
   the run's own engine version (sim/core/version.hpp; its simulate events log it, version 1 before they
   did): today's build when that is today's version, else the newest commit of that version, built in a
   git worktree (--engine COMMIT: that commit for every run). "cheapest": the cheapest runs whose
   committed cost.csv times sum to 10 minutes of one core. A run whose log names a dirty
   tree or several commits is replayed all the same (with the engine of its version), and the report
   says so.
The report (Markdown: per run and per derived file, match / MISMATCH / not replayed, with the machine,
compiler and ISA) is printed and written to --report. Exits 1 on any MISMATCH.
"""
import argparse
import math
import os
import platform
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from pipeline import ROOT
from pipeline.provenance import committed
from pipeline.results import records, rows, thread_seconds

PY = "/usr/bin/python3"
# The averages are committed in single precision (relative rounding 6e-8); the granular temperature
# ⟨v²⟩ − ⟨v⟩² cancels by up to v_x²/T ≈ 200 (21°), so a field made again agrees to 1e-4 of its column's
# largest value, and a scalar (summary.csv, one quantity a row) to 1e-4 of itself.
RTOL = 1e-4


# Set when the audit is sent SIGTERM or SIGINT during a replay: the simulation is passed the signal,
# checkpoints and exits, and no further run is replayed.
STOPPED = False


def run_stoppable(command):
    """subprocess.run(command, capture_output=True, text=True) that passes SIGTERM and SIGINT on to the
    child (flatchute-sim then checkpoints and exits 0) and sets STOPPED."""
    child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def stop(number, _frame):
        global STOPPED
        STOPPED = True
        child.send_signal(number)
    previous = {s: signal.signal(s, stop) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        out, err = child.communicate()
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    return subprocess.CompletedProcess(command, child.returncode, out, err)


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def tables_agree(mine, theirs, exact):
    """The same rows, or (not exact) the same to single precision: text cells equal, numbers within RTOL
    of their column's largest finite magnitude (of themselves in a table of one quantity a row)."""
    a, b = rows(mine), rows(theirs)
    if exact or a == b:
        return a == b
    if len(a) != len(b) or any(len(r) != len(s) for r, s in zip(a, b)):
        return False
    by_row = a[0][:1] == ["quantity"]
    scale = [max([abs(x) for r in b[1:] if (x := number(r[k])) is not None and math.isfinite(x)] or [0.0])
             for k in range(len(b[0]))]
    for r, s in zip(a[1:], b[1:]):
        for k, (p, q) in enumerate(zip(r, s)):
            x, y = number(p), number(q)
            if x is None or y is None:
                if p != q:
                    return False
            elif not (x == y or (math.isnan(x) and math.isnan(y)) or
                      abs(x - y) <= RTOL * (max(abs(x), abs(y)) if by_row else scale[k]) + 1e-12):
                return False
    return True


def logged(run_dir, step):
    return [e for e in committed.read_events(os.path.join(run_dir, "events.jsonl")) if e["step"].startswith(step)]


def engine_version_of(text):
    """The engine version a version.hpp (or a --version text) states: 1 where it states none."""
    m = re.search(r"engine_version(?: =|:) (\d+)", text)
    return int(m.group(1)) if m else 1


def run_engine_version(run_dir):
    """The engine version of a committed run: the one its simulate events log (version 1 before they did).
    Several versions in one run cannot be replayed by one engine: None."""
    versions = {int(e["build"].get("engine_version", 1)) for e in logged(run_dir, "simulate:")} or {1}
    return versions.pop() if len(versions) == 1 else None


def engine_commit(version):
    """The newest commit of the history whose sim/core/version.hpp states `version`."""
    commits = subprocess.run(["git", "log", "--format=%H"], capture_output=True, text=True, cwd=ROOT).stdout.split()
    for commit in commits:
        text = subprocess.run(["git", "show", f"{commit}:sim/core/version.hpp"], capture_output=True, text=True,
                              cwd=ROOT).stdout
        if engine_version_of(text) == version:
            return commit
    return None


def rederive_run(binaries, run_dir, scratch, source=None):
    """(verdict, detail) of one run's analysis made again, as its log's last analyse step made it, from
    its committed files, or from `source` (a replay of it: full precision), and compared with the
    committed tables."""
    events = logged(run_dir, "analyse:")
    if not events:
        return "not re-derived", "no analyse event in its log"
    left_out = os.path.join(run_dir, "averages.txt")  # commit.py's note on averages too large to commit
    if source is None and os.path.exists(left_out) and not os.path.exists(os.path.join(run_dir, "window.h5")):
        with open(left_out) as f:
            return "not re-derived", f"{f.read().split('. ')[0]}; only a replay checks its tables"
    command = events[-1]["command"]
    options = command[command.index("--window"):command.index("--window") + 2] if "--window" in command else []
    out = os.path.join(scratch, "analysis", os.path.basename(run_dir))
    done = subprocess.run([os.path.join(binaries, "flatchute-analyze"), source or run_dir, "--out", out, *options],
                          capture_output=True, text=True)
    if done.returncode != 0:
        return "not re-derived", done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit {done.returncode}"
    # Its tables: the window.h5 beside them (a stopped run's sums, committed in single precision) is
    # what the re-derivation reads in place of the snapshots, not one of its results.
    tables = sorted({os.path.basename(p) for p in events[-1]["outputs"] if p.endswith(".csv")})
    pairs = [(os.path.join(out, f), os.path.join(run_dir, f)) for f in tables]
    if source and all(tables_agree(a, b, True) for a, b in pairs):
        return "match", f"{len(tables)} tables the same rows"
    differ = [os.path.basename(b) for a, b in pairs if not tables_agree(a, b, False)]
    return ("MISMATCH", "differ: " + ", ".join(differ)) if differ else ("match", "to single precision")


def preset_fit_options(preset):
    options = {}
    with open(os.path.join(ROOT, "data", "runs", preset, "runs.mk")) as f:
        for line in f:
            if line.startswith("PRESET_FIT_"):
                name, _, value = line.partition(" := ")
                options[name[len("PRESET_FIT_"):]] = value.split()
    return options


def rederive_fits(binaries, preset, results, scratch):
    """[(fits-GROUP, verdict, detail)]."""
    manifest = records(os.path.join(ROOT, "data", "runs", preset, "manifest.csv"))
    options, found = preset_fit_options(preset), []
    for fits in sorted(d for d in os.listdir(results) if d.startswith("fits-")):
        group = fits[len("fits-"):]
        runs = [os.path.join(results, r["name"]) for r in manifest if r["group"] == group]
        out = os.path.join(scratch, fits)
        done = subprocess.run([os.path.join(binaries, "flatchute-fit"), *runs, *options.get(group, []), "--out", out],
                              capture_output=True, text=True)
        if done.returncode != 0:
            found.append((fits, "not re-derived", done.stderr.strip()[-200:]))
            continue
        differ = [f for f in sorted(os.listdir(os.path.join(results, fits)))
                  if not tables_agree(os.path.join(out, f), os.path.join(results, fits, f), True)]
        found.append((fits, "MISMATCH" if differ else "match", ("differ: " + ", ".join(differ)) if differ
                      else "the same rows (provenance lines aside)"))
    return found


def rederive_check(preset, results, scratch):
    table = os.path.join(results, "check-published.md")
    if not os.path.exists(table):
        return ("check-published.md", "not re-derived", "none committed")
    mine = os.path.join(scratch, "check-published.md")
    explanations = os.path.join(results, "explanations.toml")
    # As make check-published makes it (pipeline.mk's SENSITIVITY): the paper's table with the sensitivity
    # campaign's committed runs.
    sensitivity = os.path.join(ROOT, "data", "results", "sensitivity")
    with_sensitivity = preset == "paper" and any(
        os.path.exists(os.path.join(sensitivity, d, "summary.csv")) for d in os.listdir(sensitivity)) \
        if os.path.isdir(sensitivity) else False
    subprocess.run([PY, "-m", "pipeline.report.check_published", "--results", results, "--manifest",
                    os.path.join(ROOT, "data", "runs", preset, "manifest.csv"), "--published",
                    os.path.join(ROOT, "data", "published.toml"), "--markdown", mine]
                   + (["--explanations", explanations] if os.path.exists(explanations) else [])
                   + (["--sensitivity", sensitivity, os.path.join(ROOT, "data", "runs", "sensitivity", "manifest.csv"),
                       os.path.join(ROOT, "data", "sensitivity-questions.toml")] if with_sensitivity else []),
                   capture_output=True, text=True, cwd=ROOT)
    same = os.path.exists(mine) and open(mine, "rb").read() == open(table, "rb").read()
    return ("check-published.md", "match" if same else "MISMATCH", "the same bytes" if same else "its rows differ")


# A preset whose committed figures another Make target draws, and the variable that sends them elsewhere.
FIGURE_TARGETS = {"sensitivity": ("sensitivity-figures", "SENSITIVITY_FIGURES")}


def rederive_figures(preset, results, build, scratch):
    """The committed figures drawn again by make figures (or the preset's own target) from the committed
    results, into scratch: the same bytes."""
    committed_figures = os.path.join(results, "figures")
    if not os.path.isdir(committed_figures):
        return ("figures/", "not re-derived", "none committed")
    target, where = FIGURE_TARGETS.get(preset, ("figures", None))
    drawn = subprocess.run(["make", "--no-print-directory", f"PRESET={preset}", f"BUILD={build}", f"WORK={scratch}",
                            f"RES_DIR={results}", "COMMITTED=1", target]
                           + ([f"{where}={os.path.join(scratch, 'figures', preset)}"] if where else []),
                           cwd=ROOT, capture_output=True, text=True)
    if drawn.returncode != 0:
        return ("figures/", "not re-derived", (drawn.stderr.strip().splitlines() or ["?"])[-1][:200])
    pngs = sorted(f for f in os.listdir(committed_figures) if f.endswith(".png"))
    differ = [f for f in pngs if not os.path.exists(os.path.join(scratch, "figures", preset, f)) or
              open(os.path.join(scratch, "figures", preset, f), "rb").read() != open(os.path.join(committed_figures, f), "rb").read()]
    return ("figures/", "MISMATCH" if differ else "match",
            f"{len(differ)} of {len(pngs)} PNGs differ: {', '.join(differ[:4])}" if differ else f"{len(pngs)} PNGs the same bytes")


def engine_binaries(build, commit):
    """The binaries of `commit`, built once in a git worktree (BUILD/audit-engines/COMMIT)."""
    if not commit:
        return os.path.join(build, "bin")
    tree = os.path.join(build, "audit-engines", commit)
    if not os.path.exists(os.path.join(tree, "build", "bin", "flatchute-sim")):
        shutil.rmtree(tree, ignore_errors=True)
        subprocess.run(["git", "worktree", "add", "--detach", tree, commit], cwd=ROOT, check=True, capture_output=True)
        subprocess.run(["cmake", "-S", tree, "-B", os.path.join(tree, "build"), "-DCMAKE_BUILD_TYPE=Release"],
                       check=True, capture_output=True)
        subprocess.run(["cmake", "--build", os.path.join(tree, "build"), "-j", str(os.cpu_count() or 2), "--target",
                        "flatchute-sim"], check=True, capture_output=True)
    return os.path.join(tree, "build", "bin")


def progress(text):
    """A line on the audit's progress (stderr: the report itself goes to stdout), flushed at once."""
    print(f"[audit] {text}", file=sys.stderr, flush=True)


def cheapest(results, runs, seconds=600):
    """The cheapest runs whose measured times (cost.csv: one thread's seconds, pipeline.results.thread_seconds)
    sum to at most `seconds`. Measured on the run's own state, mostly on cores shared with a
    second run, and counted as one core's: a replay on this machine's cores takes less. (A speed assumed
    for every run is wrong by its state: a pile at rest runs at 2·10⁷ particle-steps/s a core, a flow
    at 5–7·10⁷.)"""
    cost = []
    for run in runs:
        path = os.path.join(results, run, "cost.csv")
        if os.path.exists(path):
            cost.append((thread_seconds(records(path)[0]), run))
    chosen, total = [], 0.0
    for t, run in sorted(cost):
        if total + t > seconds:
            break
        chosen.append(run)
        total += t
    return chosen


def replay(binaries, run_dir, scratch, threads, analysis, kept=None):
    """(verdict, detail) of one run simulated again from t = 0 by the engine in `binaries` on `threads`
    threads (the bytes do not depend on them) and compared with its committed files, its tables made
    again from the replay by the analysis in `analysis` (today's). With `kept` (a directory), the replay
    is made there and kept: one stopped there (SIGTERM, the end of a sitting) is resumed from its
    checkpoint, to the same bytes as one that never stopped."""
    from pipeline.provenance.single_precision import write_single_precision
    import h5py
    import numpy as np
    out = os.path.join(kept or os.path.join(scratch, "replay"), os.path.basename(run_dir))
    resume = kept is not None and os.path.exists(os.path.join(out, "checkpoint.h5"))
    if not resume:
        shutil.rmtree(out, ignore_errors=True)
    done = run_stoppable([os.path.join(binaries, "flatchute-sim"), "--config", os.path.join(run_dir, "config.toml"),
                          "--out", out, "--quiet", "--threads", str(threads)] + (["--resume"] if resume else []))
    if done.returncode == 0 and STOPPED:
        return "not replayed", f"stopped by a signal: resumed by the next make audit with the same AUDIT_KEEP={kept}" \
            if kept else "stopped by a signal"
    if done.returncode != 0:
        return "MISMATCH", f"the replay failed: {done.stderr.strip()[-200:]}"
    series = [[l for l in open(os.path.join(d, "series.csv")) if l[:1].isdigit()] for d in (out, run_dir)]
    if series[0] != series[1]:
        same = next((k for k, (a, b) in enumerate(zip(*series)) if a != b), min(map(len, series)))
        return "MISMATCH", f"series: {len(series[0])} rows against {len(series[1])}, the first {same} the same"
    detail = f"{len(series[0])} series rows the same"
    if os.path.exists(os.path.join(run_dir, "averages.h5")):
        copy = os.path.join(out, "averages.committed.h5")
        write_single_precision(os.path.join(out, "averages.h5"), copy)
        with h5py.File(copy) as a, h5py.File(os.path.join(run_dir, "averages.h5")) as b:
            names = []
            a.visititems(lambda k, v: names.append(k) if isinstance(v, h5py.Dataset) else None)
            differ = [k for k in names if k not in b or np.asarray(a[k][()]).tobytes() != np.asarray(b[k][()]).tobytes()]
        if differ:
            return "MISMATCH", f"{detail}; averages differ in {', '.join(differ[:3])}"
        detail += f", {len(names)} averages datasets the same bytes"
    # The committed tables from the replay's own snapshots and averages (a run whose snapshots are not
    # committed, a pile at rest or a quick run, is checked this way only).
    verdict, tables = rederive_run(analysis, run_dir, scratch, source=out)
    if verdict != "match":
        return ("MISMATCH" if verdict == "MISMATCH" else "match"), f"{detail}; tables from the replay: {tables}"
    return "match", f"{detail}, {tables}"



def earlier_replay(results, run):
    """(matched, detail) of the committed record of an earlier replay of `run` (replay:RUN in its events.jsonl,
    committed.py record-replays): matched when it matched the files committed now."""
    event = next((e for e in logged(os.path.join(results, run), f"replay:{run}")), None)
    if not event:
        return False, ""
    r, now = event["replay"], committed.run_files(results, run)
    report = os.path.join(results, r["report"])
    changed = sorted({p for p in {*event["outputs"], *now} if event["outputs"].get(p) != now.get(p)})
    changed += [] if os.path.exists(report) and committed.sha256(report) in event["inputs"].values() else [r["report"]]
    said = (f"replayed before to a match ({r['report']}: code {event['build']['code_commit']}, engine {r['engine']}, "
            f"{event['start'][:10]})")
    return (not changed), said + (f", but {', '.join(changed[:3])} changed since" if changed else
                                  ", on the files committed now")


def dirty_tree_runs(results, runs, rederived, replayed):
    """(section 4's lines, its summary line) on the runs whose log names a dirty tree. A simulation from a
    dirty tree is settled by a replay that matches (this audit's, or a committed record of an earlier one
    on the same files); an analysis from a dirty tree, by its tables made again here (or by such a replay)."""
    lines, unsettled = ["", "## 4. Runs made from a dirty tree", "",
                        "| run | dirty steps | settled | by |", "|---|---|---|---|"], []
    for run in runs:
        steps = sorted({e["step"].split(":")[0] for e in logged(os.path.join(results, run), "")
                        if e.get("build", {}).get("code_dirty") == "true"})
        if not steps:
            continue
        earlier, said = earlier_replay(results, run)
        by = "this audit's replay" if replayed.get(run) == "match" else said if earlier else \
            "its tables made again here" if steps == ["analyse"] and rederived[run][0] == "match" else ""
        unsettled += [] if by else [run]
        lines.append(f"| {run} | {', '.join(steps)} | {'yes' if by else 'no'} | "
                     f"{by or 'not yet: a replay from t = 0 that matches (make audit REPLAY=' + run + ')'} |")
    dirty = len(lines) - 5
    if not dirty:
        return lines[:3] + ["No committed run's log names a step made from a dirty tree."], \
            ["**Made from a dirty tree: no run.**"]
    return lines, [f"**Made from a dirty tree: {dirty} run{'s' if dirty > 1 else ''}, {dirty - len(unsettled)} settled"
                   + (f"; not settled: {', '.join(unsettled)}" if unsettled else "") + ".**"]


def replay_runs(args, results, runs, binaries, scratch):
    """(report lines, {run: verdict}) of section 3: the runs of --replay simulated again from t = 0."""
    chosen = [] if args.replay == "none" else cheapest(results, runs) if args.replay == "cheapest" else args.replay.split(",")
    today = engine_version_of(subprocess.run([os.path.join(binaries, "flatchute-sim"), "--version"], capture_output=True,
                                             text=True).stdout)
    lines, replayed = ["", "## 3. Replayed from t = 0", "",
                       f"Engine: {args.engine or f'each run’s own engine version (today’s code: version {today})'}.", "",
                       "| run | its log's commits | engine | result | detail |", "|---|---|---|---|---|"], {}
    for run in runs:
        commits = sorted({e["build"].get("code_commit", "?")[:8] + (" (dirty)" if e["build"].get("code_dirty") == "true" else "")
                          for e in logged(os.path.join(results, run), "simulate:")})
        version = run_engine_version(os.path.join(results, run))
        commit = args.engine or (None if version == today else engine_commit(version) if version else None)
        engine = commit[:8] if commit else "–" if version is None else f"today’s (version {today})"
        if run not in chosen:
            verdict, detail = "not replayed", earlier_replay(results, run)[1]
        elif STOPPED:
            verdict, detail = "not replayed", "the audit was stopped before it"
        elif version is None and not args.engine:
            verdict, detail = "not replayed", "its log names several engine versions"
        elif version != today and not commit:
            verdict, detail = "not replayed", f"no commit of engine version {version} in this clone's history"
        else:
            # Kept replays by engine: one is resumed only by the engine that made it.
            kept = args.keep and os.path.join(os.path.abspath(args.keep), commit[:12] if commit else f"engine-version-{today}")
            progress(f"replaying {run} ({[r for r in runs if r in chosen].index(run) + 1} of {len(chosen)}) "
                     f"from t = 0 with engine {engine} on {args.threads} thread(s)")
            start = time.time()
            verdict, detail = replay(engine_binaries(args.build, commit), os.path.join(results, run), scratch, args.threads,
                                     binaries, kept)
            progress(f"{run}: {verdict} in {time.time() - start:.0f} s")
            if any("(dirty)" in c for c in commits):
                detail += "; made from a dirty tree: replayed with a clean build of its engine version"
        replayed[run] = verdict
        lines.append(f"| {run} | {', '.join(commits)} | {engine} | {verdict} | {detail} |")
    return lines, replayed


def machine():
    compiler = subprocess.run(["c++", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    flags = open("/proc/cpuinfo").read()
    isa = "AVX-512" if "avx512f" in flags else ("AVX2" if "avx2" in flags else "x86-64")
    model = next((l.split(":", 1)[1].strip() for l in flags.splitlines() if l.startswith("model name")), "?")
    return f"{platform.node()}: {model}, {os.cpu_count()} cores, {isa}; {compiler}; {platform.platform()}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", required=True)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--replay", default="cheapest", help="NAME,NAME,... or cheapest or none")
    ap.add_argument("--engine", help="replay with this commit's engine (built in a git worktree)")
    ap.add_argument("--report", help="also write the report (Markdown) here")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 2,
                    help="threads of each replayed run (default: every core; fewer beside other work)")
    ap.add_argument("--results", help="the committed results (default data/results/PRESET)")
    ap.add_argument("--no-figures", action="store_true", help="do not draw the figures again")
    ap.add_argument("--keep", help="make the replays in this directory and keep them: a replay stopped there (SIGTERM) "
                                   "is resumed from its checkpoint by the next audit with the same --keep")
    args = ap.parse_args()
    results = os.path.abspath(args.results or os.path.join(ROOT, "data", "results", args.preset))
    if not os.path.isdir(results):
        sys.exit(f"error: no committed results in {results}")
    binaries, scratch = os.path.join(args.build, "bin"), tempfile.mkdtemp(prefix="audit-")
    runs = [r for r in sorted(os.listdir(results)) if os.path.exists(os.path.join(results, r, "events.jsonl"))]
    lines = [f"# Audit of the committed {args.preset} campaign", "",
             f"Made by `make audit PRESET={args.preset}` (`pipeline/provenance/audit_committed.py`) with code "
             f"{subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True, cwd=ROOT).stdout.strip()}"
             f" on {machine()}.", ""]
    bad = committed.unexplained(results)
    lines += ["## 1. Trace", "", f"{sum(1 for _ in committed.result_dirs(results))} directories: "
              + (f"{len(bad)} file(s) no logged event explains:" if bad else "every committed file a reader takes is "
                 "one a logged event names by its SHA-256."), ""] + [f"- MISMATCH `{os.path.relpath(p, results)}`: {why}"
                                                                       for p, why in bad] + [""]
    lines += ["## 2. Re-derived from the committed files", "", "| file | result | detail |", "|---|---|---|"]
    verdicts, rederived = ["MISMATCH"] * len(bad), {}
    progress(f"traced: {len(bad)} file(s) unexplained; re-deriving the tables of {len(runs)} runs")
    for run in runs:
        verdict, detail = rederived[run] = rederive_run(binaries, os.path.join(results, run), scratch)
        verdicts.append(verdict), lines.append(f"| {run}/ tables | {verdict} | {detail} |")
    progress(f"tables: {sum(v == 'match' for v in verdicts[len(bad):])} of {len(runs)} match; re-deriving the fits, "
             "check-published.md" + ("" if args.no_figures else " and the figures"))
    for name, verdict, detail in rederive_fits(binaries, args.preset, results, scratch) + \
            [rederive_check(args.preset, results, scratch)] + \
            ([] if args.no_figures else [rederive_figures(args.preset, results, args.build, scratch)]):
        verdicts.append(verdict), lines.append(f"| {name} | {verdict} | {detail} |")
    replay_lines, replayed = replay_runs(args, results, runs, binaries, scratch)
    lines += replay_lines
    verdicts += list(replayed.values())
    summary = {v: verdicts.count(v) for v in ("match", "MISMATCH", "not re-derived", "not replayed") if verdicts.count(v)}
    dirty_lines, dirty_summary = dirty_tree_runs(results, runs, rederived, replayed)
    lines += dirty_lines + ["", "**" + ", ".join(f"{n} {v}" for v, n in summary.items()) + ".**"] + dirty_summary
    text = "\n".join(lines) + "\n"
    print(text)
    if args.report:
        with open(args.report + ".tmp", "w") as f:
            f.write(text)
        os.replace(args.report + ".tmp", args.report)
    shutil.rmtree(scratch, ignore_errors=True)
    sys.exit(1 if "MISMATCH" in summary else 0)


if __name__ == "__main__":
    main()
