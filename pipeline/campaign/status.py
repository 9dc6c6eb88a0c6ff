"""make campaign-status: each run's state, simulated time and hours left at its measured speed (the cost
model's for a run not measured on this machine)."""
import json
import os
import re
import time

from pipeline.campaign import cost
from pipeline.campaign.preset import Preset, at_rest_since, averaging_state, last_progress, last_time, toml_value
from pipeline.campaign.slurm import slurm_queue
from pipeline.campaign.stop_rule import rest_interval


def speeds(preset):
    """Measured simulated time units per wall-clock hour, per run (its chunks together)."""
    total = {}
    if os.path.exists(preset.speeds):
        for line in open(preset.speeds):
            e = json.loads(line)
            t, s = total.get(e["run"], (0.0, 0.0))
            total[e["run"]] = (t + max(0.0, e["to"] - e["from"]), s + e["seconds"])
    return {run: 3600 * t / s for run, (t, s) in total.items() if s > 0 and t > 0}


def current_speed(preset, run, recent=600):
    """A running simulation's speed now (time units per wall-clock hour), from its latest progress line
    ("[run] step N/M t=T (..%) S steps/s ..."), when its log was written in the last `recent` seconds;
    None otherwise. Closer to what is left than the speed over all its segments, which counts the
    stretches it shared a core with other work."""
    path = os.path.join(preset.sim_dir, f"{run}.log")
    if not os.path.exists(path) or time.time() - os.path.getmtime(path) > recent:
        return None
    m = re.search(r"step (\d+)/\d+ t=([0-9.]+) .*?([0-9.]+) steps/s", last_progress(preset, run))
    if not m or int(m.group(1)) == 0:
        return None
    step, t, per_second = int(m.group(1)), float(m.group(2)), float(m.group(3))
    return 3600 * per_second * t / step


def run_status(preset, run, speed):
    cfg = os.path.join(preset.runs_dir, f"{run}.toml")
    duration = toml_value(cfg, "run", "duration", 100.0)
    window = toml_value(cfg, "averaging", "window", 500.0)
    latest = toml_value(cfg, "averaging", "latest_start", 800.0)
    run_dir = preset.run_dir(run)
    if os.path.exists(os.path.join(preset.committed_results, run, "summary.csv")) and not os.path.exists(run_dir):
        return "done (committed)", None, 0.0
    t = last_time(os.path.join(run_dir, "series.csv"))
    if not os.path.exists(os.path.join(run_dir, "series.csv")):
        t = last_time(os.path.join(preset.committed_progress, run, "series.csv"))
        source = preset.committed_progress
    else:
        source = preset.sim_dir
    finished = os.path.exists(os.path.join(run_dir, "finished.txt"))
    a = averaging_state(os.path.join(source, run))
    rest = at_rest_since(os.path.join(source, run, "series.csv"))
    if finished:
        state = "stopped" if a and a[0] == "stopped" else "done"
        left = 0.0
    elif a is None or t == 0:
        state, left = ("waiting" if t == 0 else "running"), duration - t
    elif a[0] in ("waiting", "averaging") and rest is not None:
        interval = rest_interval(toml_value(cfg, "averaging", "steady_interval", 200.0))
        state, left = f"at rest since t = {rest:g}: stopped at t ≈ {rest + interval:g} unless it moves", rest + interval - t
    elif a[0] == "waiting":
        state, left = "running, not steady yet", min(duration, latest + window) - t
    elif a[0] == "averaging":
        blocks = round(window / toml_value(cfg, "averaging", "block", 100.0))
        since = "steady since" if a[3] else "not steady by the latest start, averaging since"
        state = f"{since} t = {a[1]:g}, {a[2]} of {blocks} blocks averaged"
        left = a[1] + window - t
    else:
        state, left = a[0], 0.0
    hours = left / speed if speed else None
    return state, t, hours


def cmd_status(args):
    preset = Preset(args)
    queue = slurm_queue(preset) if args.scheduler == "slurm" else {}
    measured = speeds(preset)
    # A run not measured yet goes at the measured runs' median speed per grain: its time units per
    # hour scale as 1 / its grains (∝ its mass holdup on the preset's one channel).
    holdup = {run: toml_value(os.path.join(preset.runs_dir, f"{run}.toml"), "grains", "mass_holdup", 4.0)
              for run in preset.runs}
    per_grain = sorted(v * holdup[r] for r, v in measured.items())
    typical = per_grain[len(per_grain) // 2] if per_grain else None
    # A run with no speed measured on this machine: the cost model's hours left (make campaign-estimate).
    model = cost.model_hours_left(preset, preset.runs)
    print(f"{'run':16} {'t sqrt(D/g)':>11} {'hours left':>10}  state")
    total_hours, modelled = 0.0, 0
    for run in preset.runs:
        speed = current_speed(preset, run) or measured.get(run, typical / holdup[run] if typical else None)
        state, t, hours = run_status(preset, run, speed)
        if hours is None and not state.startswith("done") and state != "stopped" and run in model:
            hours, modelled = model[run], modelled + 1
            state += " (hours left: the cost model's)"
        total_hours += hours or 0.0
        if run in queue:
            state += f"; {queue[run]}"
        print(f"{run:16} {'' if t is None else f'{t:11.1f}'} {'' if hours is None else f'{hours:10.1f}'}  {state}")
    done = sum(1 for r in preset.runs if preset.done(r))
    print(f"\n{done} of {len(preset.runs)} runs done; about {total_hours:.1f} run-hours left at the measured speeds"
          + (f" ({modelled} runs not measured on this machine: the cost model's hours)" if modelled else "")
          + f", {total_hours / max(1, args.jobs):.1f} h with {args.jobs} at a time")
    runs, particle_steps, seconds, thread_seconds = cost.committed_cost(preset)
    if runs:
        print(f"the {runs} committed runs cost {particle_steps:.3g} particle-steps in {seconds / 3600:.1f} run-hours, "
              f"{thread_seconds / 3600:.1f} hours of one thread ("
              # cost.csv gives whole seconds: a campaign of short runs (the smoke preset's) can sum to none.
              + (f"{particle_steps / seconds:.3g} particle-steps/s a run" if seconds else "under a second each")
              + f"; data/results/{preset.name}/*/cost.csv)")
