#!/usr/bin/python3
"""make bench: flatchute against LAMMPS on the paper's channel, side by side, from the same state.

Workload: the default channel (L = 20, W = 68, H = 4, 10 % polydispersity, Table I contacts, dt = 1e-4)
at θ = 21°, timed (a) in the flowing state 50 time units after release at 21° and (b) in the dense
state of a pack settled at θ = 0 and tilted to 21°. Both states are made once by flatchute-sim and
cached under build/bench/. Each code runs the same number of steps from exactly the same state:
flatchute with 1 and 2 OpenMP threads and as two 1-thread runs at once (one a core, the way
`make figures -j2 SIM_THREADS=1` runs a preset's many simulations), LAMMPS (Debian's `lmp`, gran/hooke/history + wall/gran) on one
MPI rank; --repeats interleaved rounds of the three, the median of each reported. The one-core runs (ours on
1 thread, LAMMPS on 1 rank) are pinned to the same core, the first (on this project's VM one core is at
times 20 % slower than the other; unpinned, each code would land on either). The figure is particle-steps per second of
the stepping loop (N × steps / seconds). Peak RSS per grain (all included: libraries, grains, lists, output buffers) is measured with GNU time.
Before each round, flatchute-host-gaps spins a thread on each core for a second and reports the share
of it each core lost to the host (steps of the clock over 5 µs), and either core, and the pace at which
each did a fixed piece of arithmetic while it ran: the state of the machine the round ran in. From
the 2-thread runs' --profile it keeps each thread's work in the stages the shares split.
With --baseline DIR, the flatchute-sim of another build (the code before a change) runs beside ours on
1 and 2 threads in every round, pinned alike, and the ratios ours ÷ baseline are reported round by round.
Writes build/bench/latest.json and prints the table.
"""
import argparse
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time

from pipeline import ROOT
from pipeline.comparison.lammps_model import channel_command, resolved_config, write_lammps_data_from_snapshot
THETA = 21.0
# The performance issue's estimate of the paper's reproduction: 11 angles × 10,400 grains × 1.3e7 steps.
PAPER_PARTICLE_STEPS = 1.5e12
# The core of the one-core runs of both codes (taskset, from util-linux).
ONE_CORE = ["taskset", "-c", "0"]


def run(cmd, env=None, cwd=None):
    """Runs a child, returns (stdout+stderr, peak RSS of the children in KiB so far)."""
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=cwd)
    if p.returncode != 0:
        sys.exit(f"error: {' '.join(cmd)} failed ({p.returncode}):\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    return p.stdout + p.stderr


def peak_rss_kib(cmd, env=None):
    """Peak resident memory of one run (KiB), from GNU time. (The child's own rusage would count the
    Python interpreter it was forked from, before exec.)"""
    text = run(["/usr/bin/time", "-f", "peak-rss-kib %M"] + cmd, env=env)
    return int(re.search(r"peak-rss-kib (\d+)", text).group(1))


def make_state(sim, name, sets, out_root):
    """A cached state: the final snapshot of a flatchute run."""
    d = os.path.join(out_root, name)
    final = os.path.join(d, "final.h5")
    if os.path.exists(final):
        return final
    shutil.rmtree(d, ignore_errors=True)
    run_dir = os.path.join(d, "run")
    cmd = [sim, "--config", os.path.join(ROOT, "data/presets/channel.toml"), "--out", run_dir, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    print(f"making the {name} state: {' '.join(cmd)}", flush=True)
    run(cmd)
    snaps = sorted(os.listdir(os.path.join(run_dir, "snapshots")))
    shutil.copy(os.path.join(run_dir, "snapshots", snaps[-1]), final)
    shutil.rmtree(run_dir)
    return final


def flatchute_command(sim, state, steps, threads, out):
    shutil.rmtree(out, ignore_errors=True)
    duration = steps * 1e-4
    return [sim, "--config", os.path.join(ROOT, "data/presets/channel.toml"), "--out", out, "--quiet", "--profile",
            "--threads", str(threads), "--set", "initial.kind=\"file\"", "--set", f"initial.file=\"{state}\"",
            "--set", f"geometry.angle_deg={THETA}", "--set", f"run.duration={duration}",
            "--set", f"output.snapshot_every={duration}", "--set", f"output.checkpoint_every={duration}",
            "--set", f"output.series_every={duration}"]


def stepping_rate(text):
    return float(re.search(r"([0-9.e+]+) particle-steps/s", text).group(1))


def thread_work(text):
    """Each thread's work in the stages the shares split, as a share of the stepping time (--profile)."""
    m = re.search(r"threads' work in the stages the shares split, of the stepping time: ([0-9. /]+)", text)
    return [float(v) for v in m.group(1).split("/")] if m else []


def time_flatchute(sim, state, steps, threads, out):
    text = run((ONE_CORE if threads == 1 else []) + flatchute_command(sim, state, steps, threads, out))
    return stepping_rate(text), text


def time_two_runs(sim, state, steps, out):
    """Two 1-thread runs at once, one on each core, as `make figures -j2 SIM_THREADS=1` runs a preset's
    simulations: the sum of their rates is what the 2 cores deliver to a sweep of many runs."""
    children = [subprocess.Popen(["taskset", "-c", str(core)] + flatchute_command(sim, state, steps, 1, f"{out}{core}"),
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True) for core in (0, 1)]
    texts = [c.communicate()[0] for c in children]
    for c, text in zip(children, texts):
        if c.returncode != 0:
            sys.exit(f"error: {' '.join(c.args)} failed ({c.returncode}):\n{text[-2000:]}")
    return sum(stepping_rate(text) for text in texts)


def host_gaps(gaps_probe):
    """The share of a second each core (and either) lost to the host, measured just before a round."""
    return json.loads(run([gaps_probe, "1"]))


def time_lammps(sim, data, grains, steps):
    """LAMMPS's particle-steps per second on one core, on the channel of the flatchute state's own
    settings (the resolved config of the bench's flatchute runs), and its command."""
    config = resolved_config(sim, os.path.join(ROOT, "data/presets/channel.toml"), [f"geometry.angle_deg={THETA}"])
    cmd = ONE_CORE + channel_command(config, data, steps, os.path.join(os.path.dirname(data), "lammps-series.csv"),
                                     steps, screen="log.screen")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    run(cmd, env=env, cwd=os.path.dirname(data))
    text = open(os.path.join(os.path.dirname(data), "log.screen")).read()
    m = re.search(r"Loop time of ([0-9.e+]+) on 1 procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        sys.exit(f"error: no 'Loop time' in the LAMMPS output:\n{text[-2000:]}")
    return grains * int(m.group(2)) / float(m.group(1)), cmd


def stream_bandwidth(build):
    """One thread's bandwidth (GB/s) at the dense step's working set (4 MB: the grains' arrays, the list and
    its springs, in the L3 cache) and far beyond the caches (512 MB), by flatchute-stream-probe on the
    one-core runs' core: the limit the step's bytes are compared with (docs/performance.md)."""
    text = run(ONE_CORE + [os.path.join(build, "bin", "flatchute-stream-probe"), "4", "512"])
    return [json.loads(line) for line in text.splitlines() if line.startswith("{")]


def time_state(name, state, args, sim, baseline, gaps_probe, out):
    """One state's interleaved rounds (ours on 1 and 2 threads, two 1-thread runs, LAMMPS, the baseline),
    their medians, the ratios round by round, and the peak memory: the row of latest.json."""
    data = os.path.join(out, name, "state.data")
    n = write_lammps_data_from_snapshot(state, data, 20.0, 68.0)
    row = {"grains": n}
    # Interleaved rounds (ours on 1 thread, on 2, LAMMPS): a slow spell of the machine then hits
    # every side alike instead of one side's runs.
    rates = {"flatchute_1_thread": [], "flatchute_2_thread": [], "flatchute_2_runs_1_thread": [],
             "lammps_1_rank": []}
    if baseline:
        rates.update({"baseline_1_thread": [], "baseline_2_thread": []})
    row["flatchute_2_thread_work_rounds"] = []
    row["host_gaps_rounds"] = []
    for _ in range(args.repeats):
        row["host_gaps_rounds"].append(host_gaps(gaps_probe))
        for threads in (1, 2):
            rate, text = time_flatchute(sim, state, args.steps, threads, os.path.join(out, name, f"ours{threads}"))
            rates[f"flatchute_{threads}_thread"].append(rate)
            if threads == 2:
                row["flatchute_2_thread_work_rounds"].append(thread_work(text))
            if baseline:
                rates[f"baseline_{threads}_thread"].append(
                    time_flatchute(baseline, state, args.steps, threads, os.path.join(out, name, f"base{threads}"))[0])
        rates["flatchute_2_runs_1_thread"].append(time_two_runs(sim, state, args.steps, os.path.join(out, name, "pair")))
        rates["lammps_1_rank"].append(time_lammps(sim, data, n, args.steps)[0])
    for side, all_rates in rates.items():
        row[side] = statistics.median(all_rates)
        row[f"{side}_all"] = all_rates
    row["ratio_per_core"] = row["flatchute_1_thread"] / row["lammps_1_rank"]
    row["speedup_2_threads"] = row["flatchute_2_thread"] / row["flatchute_1_thread"]
    # The same ratios round by round: the runs of a round follow each other within a minute, so
    # a slow spell of minutes, which moves the medians of the sides apart, mostly cancels there.
    def per_round(a, b):
        return [x / y for x, y in zip(rates[a], rates[b])]
    row["ratio_per_core_rounds"] = per_round("flatchute_1_thread", "lammps_1_rank")
    row["speedup_2_threads_rounds"] = per_round("flatchute_2_thread", "flatchute_1_thread")
    # What the host gives two runs, against one alone, and how much of it the 2-thread run takes:
    # a 2-thread speed-up can be no better than the first (docs/performance.md).
    row["two_runs_over_one_rounds"] = per_round("flatchute_2_runs_1_thread", "flatchute_1_thread")
    row["two_threads_over_two_runs_rounds"] = per_round("flatchute_2_thread", "flatchute_2_runs_1_thread")
    if baseline:
        for threads in (1, 2):
            row[f"over_baseline_{threads}_thread_rounds"] = per_round(f"flatchute_{threads}_thread",
                                                                      f"baseline_{threads}_thread")
    # The paper's reproduction (1.5e12 particle-steps, mostly in the steady flow) on the 2 cores.
    row["paper_hours_2_threads"] = PAPER_PARTICLE_STEPS / row["flatchute_2_thread"] / 3600
    row["paper_hours_2_runs"] = PAPER_PARTICLE_STEPS / row["flatchute_2_runs_1_thread"] / 3600
    rss_dir = os.path.join(out, name, "rss")
    shutil.rmtree(rss_dir, ignore_errors=True)
    rss = peak_rss_kib([sim, "--config", os.path.join(ROOT, "data/presets/channel.toml"), "--out", rss_dir, "--quiet",
                        "--threads", "2", "--set", "initial.kind=\"file\"", "--set", f"initial.file=\"{state}\"",
                        "--set", "run.duration=0.2", "--set", "output.snapshot_every=0.2",
                        "--set", "output.checkpoint_every=0.2"])
    row["peak_rss_bytes_per_grain"] = rss * 1024 / n
    return row


def print_report(result, args, out):
    """The table and the round-by-round ratios on the screen."""
    print(f"\nbenchmark, θ = {THETA}°, {args.steps} steps, median of {args.repeats} ({result['cpu']}, {result['date']})")
    print(f"{'state':8} {'grains':>6} {'ours 1 thr':>12} {'ours 2 thr':>12} {'2 runs×1 thr':>13} {'LAMMPS 1 rank':>14} "
          f"{'ours/LAMMPS':>11} {'2-thr speed-up':>14} {'RSS/grain':>10}")
    for name, r in result["states"].items():
        print(f"{name:8} {r['grains']:>6} {r['flatchute_1_thread']:>12.3e} {r['flatchute_2_thread']:>12.3e} "
              f"{r['flatchute_2_runs_1_thread']:>13.3e} {r['lammps_1_rank']:>14.3e} {r['ratio_per_core']:>11.2f} "
              f"{r['speedup_2_threads']:>14.2f} {r['peak_rss_bytes_per_grain']:>8.0f} B")
    for name, r in result["states"].items():
        per_core, speedup = r["ratio_per_core_rounds"], r["speedup_2_threads_rounds"]
        print(f"{name:8} round by round: ours/LAMMPS {statistics.median(per_core):.2f} (rounds {min(per_core):.2f}–"
              f"{max(per_core):.2f}), 2-thread speed-up {statistics.median(speedup):.2f} (rounds {min(speedup):.2f}–"
              f"{max(speedup):.2f})")
        host, taken = r["two_runs_over_one_rounds"], r["two_threads_over_two_runs_rounds"]
        print(f"{name:8} the host: two 1-thread runs at once gave {statistics.median(host):.2f}× one alone (rounds "
              f"{min(host):.2f}–{max(host):.2f}); the 2-thread run went at {statistics.median(taken):.2f} of them "
              f"(rounds {min(taken):.2f}–{max(taken):.2f})")
    if "baseline" in result:
        print(f"against the baseline {result['baseline']['binary']} ({result['baseline']['version']}), side by side:")
        for name, r in result["states"].items():
            parts = []
            for threads in (1, 2):
                q = r[f"over_baseline_{threads}_thread_rounds"]
                parts.append(f"{threads} thread{'s' if threads > 1 else ''} {r[f'baseline_{threads}_thread']:.3e} → "
                             f"{r[f'flatchute_{threads}_thread']:.3e}, ours/baseline {statistics.median(q):.3f} "
                             f"(rounds {min(q):.3f}–{max(q):.3f})")
            print(f"{name:8} " + "; ".join(parts))
    for name, r in result["states"].items():
        cores = [c["lost_fraction"] for g in r["host_gaps_rounds"] for c in g["cpus"]]
        either = [g["lost_fraction_either"] for g in r["host_gaps_rounds"]]
        pace = [g["cpus"][-1]["pieces_per_running_second"] / g["cpus"][0]["pieces_per_running_second"]
                for g in r["host_gaps_rounds"]]
        print(f"{name:8} host: a core lost {100 * min(cores):.1f}–{100 * max(cores):.1f} % of its time in steps of the clock "
              f"over 5 µs, either core {100 * min(either):.1f}–{100 * max(either):.1f} %; the last core ran at "
              f"{min(pace):.2f}–{max(pace):.2f} of the first's pace (flatchute-host-gaps before each round)")
        work = [w for ws in r["flatchute_2_thread_work_rounds"] for w in ws]
        if work:
            print(f"{name:8} 2 threads: each thread worked {100 * min(work):.0f}–{100 * max(work):.0f} % of the stepping time "
                  f"in the stages the shares split (--profile; the rest: waits, list builds, reorderings)")
    flowing = result["states"]["flowing"]
    print(f"(particle-steps per second of the stepping loop; '2 runs×1 thr': two 1-thread runs at once, one a core, "
          f"summed; written to {os.path.join(out, 'latest.json')})")
    print(f"the paper's {PAPER_PARTICLE_STEPS:.1e} particle-steps at the flowing state's rate on 2 cores: "
          f"{flowing['paper_hours_2_threads']:.2f} h one run at a time on 2 threads, "
          f"{flowing['paper_hours_2_runs']:.2f} h two runs at a time on 1 thread each")
    for bw in result.get("stream", []):
        print(f"one thread's bandwidth, {bw['working_set_mb']:g} MB working set: read {bw['read_gb_s']} GB/s, copy "
              f"{bw['copy_gb_s']}, triad {bw['triad_gb_s']} (flatchute-stream-probe)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--baseline", help="a build directory of other code, timed beside ours (its bin/flatchute-sim)")
    args = ap.parse_args()
    args.build = os.path.abspath(args.build)
    sim = os.path.join(args.build, "bin", "flatchute-sim")
    baseline = os.path.join(os.path.abspath(args.baseline), "bin", "flatchute-sim") if args.baseline else None
    if baseline and not os.access(baseline, os.X_OK):
        sys.exit(f"error: --baseline {args.baseline}: no executable {baseline} (build that code first)")
    gaps_probe = os.path.join(args.build, "bin", "flatchute-host-gaps")
    lmp = shutil.which("lmp") or sys.exit("error: LAMMPS (lmp) not found; `make bench` installs the Debian package lammps")
    out = os.path.join(args.build, "bench")
    os.makedirs(out, exist_ok=True)
    states = {
        "flowing": make_state(sim, "flowing", [f"geometry.angle_deg={THETA}", "run.duration=50",
                                                "output.snapshot_every=50", "output.checkpoint_every=50"], out),
        "dense": make_state(sim, "dense", ["geometry.angle_deg=0", "run.duration=20", "output.snapshot_every=20",
                                            "output.checkpoint_every=20", "initial.drop_height=0.7"], out),
    }
    result = {"date": time.strftime("%Y-%m-%d"), "cpu": platform.processor() or "", "steps": args.steps,
              "repeats": args.repeats, "theta_deg": THETA, "states": {}}
    try:
        result["cpu"] = [l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")][0]
    except (OSError, IndexError):
        pass
    result["lammps"] = run([lmp, "-h"]).splitlines()[1].strip() if run([lmp, "-h"]) else ""
    if baseline:
        result["baseline"] = {"binary": baseline, "version": run([baseline, "--version"]).splitlines()[0].strip()}
    for name, state in states.items():
        result["states"][name] = time_state(name, state, args, sim, baseline, gaps_probe, out)
    result["stream"] = stream_bandwidth(args.build)
    with open(os.path.join(out, "latest.json"), "w") as f:
        json.dump(result, f, indent=2)
    print_report(result, args, out)


if __name__ == "__main__":
    main()
