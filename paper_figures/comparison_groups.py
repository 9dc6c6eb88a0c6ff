"""The comparison runs, a figure per group (periodic y, bumpy base, H̃ = 1/3/20, μ variants,
polydispersity...: every group but the main sweep): each run's x-averaged packing-fraction map with its
secondary flow, titled with what the check's rows cite (regime, roll amplitude and its sense, ν̄, kinetic
energy). OUT.png: every run's roll amplitude beside the main sweep's at the same angle; OUT-GROUP.png:
the group's maps."""
from common import *

args = arguments(__doc__)
with open(args.manifest) as f:
    groups = sorted({row["group"] for row in csv.DictReader(f)} - {"main"})
main = {a: summary(args, run) for run, a in runs(args)}


def title(run, s):
    rolls = s["roll_amplitude"]
    sense = "up along the walls (the paper's)" if rolls[0] > 0 else "down along the walls"
    pair = f"roll pair {rolls[0]:+.4f} ± {rolls[1]:.1g} √(gD), {sense}" if s["rolls_present"][0] == 1 else \
        f"no roll pair ({rolls[0]:+.4f} ± {rolls[1]:.1g})"
    steady = "" if s["steady"][0] == 1 else ", not steady"
    return (f"{run}: θ = {angle_label(s['angle_deg'][0])}, {s['regime'][2]}{steady}; {pair};\n"
            f"ν̄ {s['bulk_packing_fraction'][0]:.3f}, KE {s['kinetic_energy'][0]:.3g} mgD")


def group_figure(group, members):
    fig, axes = plt.subplots(len(members), 1, figsize=(7, 2.3 * len(members)), squeeze=False)
    for ax, (run, _) in zip(axes[:, 0], members):
        s = summary(args, run)
        if s["regime"][2] == "stopped":
            ax.text(0.5, 0.5, f"{run}: at rest", transform=ax.transAxes, ha="center")
            ax.set_axis_off()
            continue
        yz_map(fig, ax, args, run, "packing_fraction", r"$\nu$", "magma", matplotlib.colors.Normalize(0, 0.8),
               whole_height=True)
        ax.set_title(title(run, s), fontsize=7)
    axes[-1, 0].set_xlabel("$y$  ($D$)")
    fig.tight_layout()
    save(fig, f"{args.out}-{group}")


fig, ax = plt.subplots(figsize=(6, 3.2))
labels = []
for k, group in enumerate(groups):
    members = runs(args, group)
    if not members:
        continue
    group_figure(group, members)
    for j, (run, angle) in enumerate(members):
        s = summary(args, run)
        if s["regime"][2] == "stopped":
            continue
        x = len(labels)
        labels.append(run)
        rolls = s["roll_amplitude"]
        ax.errorbar([x], [rolls[0]], yerr=[rolls[1]], fmt="o" if s["rolls_present"][0] == 1 else "x", color=f"C{k % 10}", ms=4)
        if angle in main and main[angle]["regime"][2] != "stopped":
            ax.plot([x], [main[angle]["roll_amplitude"][0]], "_", color="k", ms=10)
if not labels:
    ax.text(0.5, 0.5, "no comparison run in this preset", transform=ax.transAxes, ha="center")
ax.axhline(0, color="k", lw=0.6)
ax.set_xticks(range(len(labels)), labels, rotation=60, fontsize=6, ha="right")
ax.set_ylabel("roll amplitude  ($\\sqrt{gD}$)\n> 0: up along the walls")
ax.set_title("o: a roll pair (beyond the threshold, the same sign in every block); x: none; "
             "—: the main sweep at the same angle", fontsize=6)
fig.tight_layout()
save(fig, args.out)
