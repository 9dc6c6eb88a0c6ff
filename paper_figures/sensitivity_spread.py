"""The sensitivity campaign beside the paper campaign (docs/sensitivity.md): what changes with the seed
and with the setup.

(a) μ̂_W(θ) and (b) the kinetic energy per grain against θ: the paper's values (Table II), the paper
campaign's sweep (seed 1), each further seed and each variant at its angle, and at every angle with two
realisations or more their mean ± SD (the seed spread). (c) The regime measures (roll-pair amplitude,
bulk layering) of every realisation. (d) μ(⟨I⟩) with the seed spread in both. (e) θ_min against the
setup: each sweep's onset (bracketed, or the bound an all-stopped sweep gives), beside the paper's.
Runs at rest count for θ_min only.
"""
import argparse
import math
import tomllib

from common import np, plt, published, save
from pipeline.results import Results

ap = argparse.ArgumentParser(description=__doc__)
ap.add_argument("--results", required=True, help="the paper campaign's results (data/results/paper)")
ap.add_argument("--manifest", required=True)
ap.add_argument("--sensitivity", required=True, help="the sensitivity campaign's results (data/results/sensitivity)")
ap.add_argument("--sensitivity-manifest", required=True)
ap.add_argument("--questions", required=True, help="data/sensitivity-questions.toml")
ap.add_argument("--out", required=True, help="output path without extension (.png and .pdf are written)")
args = ap.parse_args()
with open(args.questions, "rb") as f:
    groups = tomllib.load(f)["group"]
pub = published()


def committed(results, manifest):
    """[(name, group, angle, summary)] of the runs analysed."""
    return [r for r in Results(results, manifest).runs if r[3] is not None]


paper = committed(args.results, args.manifest)
sens = committed(args.sensitivity, args.sensitivity_manifest)
flows = lambda s: s["regime"][2] != "stopped"
# The side-wall sweep's realisations at each angle: the paper's run (seed 1) and the seeds'.
real = {}
for name, group, angle, s in [r for r in paper if r[1] == "main"] + \
        [r for r in sens if groups.get(r[1], {}).get("kind") == "realisation" and groups[r[1]]["stands_for"] == "main"]:
    real.setdefault(round(angle), []).append((name, s))
variants = [r for r in sens if groups.get(r[1], {}).get("stands_for") == "main" and groups[r[1]]["kind"] == "variant"]

fig = plt.figure(figsize=(11, 6.6))
grid = fig.add_gridspec(2, 3)
a, b, c = (fig.add_subplot(grid[0, k]) for k in range(3))
d, e = fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1:])


def spread_panel(ax, quantity, ylabel, paper_values=None, log=False):
    for angle, rs in sorted(real.items()):
        values = [s[quantity][0] for _, s in rs if flows(s) and math.isfinite(s[quantity][0])]
        for k, (name, s) in enumerate(rs):
            if flows(s):
                ax.plot(angle + 0.08 * k, s[quantity][0], "o", ms=3.5, color="tab:blue" if k == 0 else "tab:cyan",
                        label=None)
        if len(values) >= 2:
            ax.errorbar(angle - 0.2, np.mean(values), yerr=np.std(values, ddof=1), fmt="_", ms=10, capsize=3,
                        color="k", lw=1.2)
    for name, group, angle, s in variants:
        if flows(s):
            ax.plot(angle + 0.3, s[quantity][0], "D", ms=4, mfc="none", color="tab:green")
    if paper_values:
        ax.plot([float(k) for k in paper_values], list(paper_values.values()), "*", ms=7, color="tab:red")
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("θ  (°)")
    ax.set_ylabel(ylabel)


spread_panel(a, "wall_friction", "$\\hat\\mu_W$", pub["wall_friction"]["values"])
spread_panel(b, "kinetic_energy", "kinetic energy per grain  (mgD)", log=True)
a.set_title("(a) μ̂_W: seed spread (mean ± SD), variants", fontsize=8)
b.set_title("(b) kinetic energy", fontsize=8)

for angle, rs in sorted(real.items()):
    for k, (name, s) in enumerate(rs):
        if flows(s):
            c.plot(angle + 0.08 * k, s["roll_amplitude"][0], "o", ms=3.5, color="tab:red" if k == 0 else "salmon")
            c.plot(angle + 0.08 * k, s["layering"][0], "s", ms=3.5, color="tab:blue" if k == 0 else "tab:cyan")
c.axhline(0.02, color="tab:blue", ls="--", lw=0.8)
c.axhline(0, color="k", lw=0.6)
c.set_xlabel("θ  (°)")
c.set_ylabel("roll amplitude ● ($\\sqrt{gD}$), layering ■")
c.set_title("(c) regime measures, every run", fontsize=8)

for angle, rs in sorted(real.items()):
    pts = [(s["mean_inertial_number"][0], s["effective_friction"][0]) for _, s in rs if flows(s)]
    if not pts:
        continue
    i, mu = np.array(pts).T
    d.errorbar(i.mean(), mu.mean(), xerr=i.std(ddof=1) if len(pts) > 1 else 0, yerr=mu.std(ddof=1) if len(pts) > 1 else 0,
               fmt="o", ms=3.5, capsize=2, color="k")
    d.annotate(f"{angle}°", (i.mean(), mu.mean()), fontsize=6, xytext=(3, -8), textcoords="offset points")
for name, law in (("unidirectional", "tab:blue"), ("convective", "tab:red")):
    m = pub["mu_i"][name]
    grid = np.linspace(0.05, 0.8, 100)
    d.plot(grid, m["mu_s"] + (m["mu_2"] - m["mu_s"]) / (1 + m["I_0"] / grid), color=law, lw=0.8, label=f"paper, {name}")
d.set_xlabel("⟨I⟩")
d.set_ylabel("μ")
d.set_title("(d) μ(⟨I⟩): mean ± SD over the realisations", fontsize=8)
d.legend(fontsize=6)

# θ_min per sweep: the paper campaign's two and each sensitivity sweep (a periodic cell, a base).
sweeps = [("side walls, W = 68 D (paper campaign)", [(a, flows(s)) for _, g, a, s in paper if g == "main"])]
periodic_paper = [(a, flows(s)) for _, g, a, s in paper if g == "periodic_y"]
for group, spec in groups.items():
    runs = [(a, flows(s)) for _, g, a, s in sens if g == group]
    if spec["stands_for"] in ("periodic_y", "bumpy") and runs:
        if spec.get("joins"):
            runs += [(a, f) for a, f in (periodic_paper if spec["stands_for"] == "periodic_y" else
                                         [(a, flows(s)) for _, g, a, s in paper if g == "bumpy"])
                     if all(round(a) != round(b) for b, _ in runs)]
        sweeps.append((spec["label"], runs))
for k, (label, runs) in enumerate(sweeps):
    stopped = [a for a, f in runs if not f]
    flowing = [a for a, f in runs if f and (not stopped or a > max(stopped))]
    if flowing and stopped:
        e.errorbar(min(flowing) - 0.5, k, xerr=0.5, fmt="o", color="k", capsize=3)
    elif stopped:
        e.annotate("", (max(stopped) + 1.5, k), (max(stopped), k), arrowprops={"arrowstyle": "->"})
        e.plot(max(stopped), k, ">", color="k")
    elif flowing:
        e.annotate("", (min(flowing) - 1.5, k), (min(flowing), k), arrowprops={"arrowstyle": "->"})
        e.plot(min(flowing), k, "<", color="k")
e.axvspan(pub["periodic_y"]["theta_min_low"], pub["periodic_y"]["theta_min_high"], color="tab:red", alpha=0.15,
          label="paper, periodic y, small cell")
e.axvline(pub["theta_min"]["value"], color="tab:red", ls="--", lw=0.8, label="paper, side walls")
e.set_yticks(range(len(sweeps)), [label for label, _ in sweeps], fontsize=6)
e.set_xlabel("θ_min  (°): ● bracketed (between the largest stopped and the smallest flowing angle), "
             "\n▶ above the largest stopped, ◀ below the smallest flowing")
e.xaxis.label.set_size(7)
e.set_title("(e) θ_min against the setup", fontsize=8)
e.legend(fontsize=6, loc="lower right")

a.plot([], [], "o", color="tab:blue", label="paper campaign (seed 1)")
a.plot([], [], "o", color="tab:cyan", label="seeds 2–4")
a.plot([], [], "_", color="k", ms=10, label="mean ± SD of the realisations")
a.plot([], [], "D", mfc="none", color="tab:green", label="setup variants")
a.plot([], [], "*", color="tab:red", label="paper (Table II)")
fig.suptitle(f"sensitivity campaign: {len(sens)} runs committed", fontsize=9, y=0.995)
fig.legend(*a.get_legend_handles_labels(), loc="upper center", ncol=5, fontsize=7, bbox_to_anchor=(0.5, 0.97))
fig.tight_layout(rect=(0, 0, 1, 0.93))
save(fig, args.out)
