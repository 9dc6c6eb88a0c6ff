"""The table and the figure of docs/fidelity.md from the comparison runs' series (pipeline/comparison/runner.py)."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from pipeline.comparison.names import NAMES, label, start_name  # noqa: E402

# When two runs from one state part: LAMMPS against the variant that is its model (round-off, then
# chaos), our default against that variant (the readings), and each reading alone against the default
# (what that reading does before chaos swamps it).
PARTING_TIMES = [1, 2, 3, 5, 10, 20, 50]
PAIRS = [("lammps-code", "lammps"), ("flatchute", "lammps")] + [
    (f"only-{key}", "flatchute") for key in ("sliding_spring", "damping", "dashpot_velocity", "spring_turn")]
WINDOWS = [(0, 20), (20, 50), (90, 110), (190, 210), (290, 310), (390, 410), (450, 500)]
# In the figure the colour is the code and its readings; the packs other than s1 are paler, each with a
# line of its own.
STYLE = {"flatchute": ("tab:blue", "-"), "lammps": ("tab:red", "-"), "lammps-code": ("k", "--"),
         "only-sliding_spring": ("tab:orange", ":"), "only-damping": ("tab:green", ":"),
         "only-dashpot_velocity": ("tab:purple", ":"), "only-spring_turn": ("tab:brown", ":")}
PACK_LINE = {"settled-s2": "-", "settled-s3": "-.", "settled-s4": (0, (1, 1))}


def line_style(r, runs):
    """Colour, line, width and opacity of run r's curve: its reading's, paler for the other packs, and
    wide and faint under a longer run of the same reading from the same state (whose start it is)."""
    colour, ls = STYLE[label(r)]
    ls, alpha = PACK_LINE.get(r["state"], ls), 1.0 if r["state"] in ("settled-s1", "developed-21") else 0.5
    outlasted = any(o is not r and label(o) == label(r) and o["state"] == r["state"] and o["angle"] == r["angle"]
                    and o["duration"] > r["duration"] for o in runs)
    return {"color": colour, "ls": ls, "lw": 3 if outlasted else 1, "alpha": 0.3 if outlasted else alpha,
            "zorder": 1 if outlasted else 2}


def write_report(runs, read_series, window_mean, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    rows = []
    header = "| θ, start | code, contact.model | end t | " + " | ".join(f"KE, v_x over [{a}, {b}]" for a, b in WINDOWS) + " |"
    rows.append(header)
    rows.append("|" + "---|" * (3 + len(WINDOWS)))
    for r in runs:
        s = read_series(r["name"])
        if s is None:
            continue
        cells = []
        for a, b in WINDOWS:
            ke, vx = window_mean(s, a, b, 1), window_mean(s, a, b, 2)
            cells.append("–" if ke is None else f"{ke:.3g}, {vx:.3g}")
        who = NAMES[label(r)]
        end = f"{s[-1][0]:g}" + ("" if s[-1][0] >= r["duration"] else " (running)")
        rows.append(f"| {r['angle']}°, {start_name(r['state'])} | {who} | {end} | " + " | ".join(cells) + " |")
    with open(os.path.join(out_dir, "table.md"), "w") as f:
        f.write("Mean translational kinetic energy per grain (mgD) and mean v_x (sqrt(gD)) over time windows "
                "(sqrt(D/g)), from docs/fidelity/series/ (`python3 -m pipeline.comparison.runner report`).\n\n")
        f.write("\n".join(rows) + "\n")
    write_parting(runs, read_series, out_dir)
    angles = sorted({r["angle"] for r in runs})
    # A row of panels, and below each its legend (the 16° panel holds a dozen runs).
    fig, axes = plt.subplots(2, len(angles), figsize=(4 * len(angles), 5.6), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 2]})
    for ax, key, angle in zip(axes[0], axes[1], angles):
        for r in runs:
            s = read_series(r["name"]) if r["angle"] == angle else None
            if s is None:
                continue
            ax.plot([p[0] for p in s], [p[2] for p in s], **line_style(r, runs),
                    label=f"{NAMES[label(r)]}, {start_name(r['state'])}" + ("" if r["duration"] == 500 else f", to {r['duration']:g}"))
        ax.set_title(f"θ = {angle}°", fontsize=9)
        ax.set_xlabel("t  ($\\sqrt{D/g}$)")
        ax.set_ylabel("mean $v_x$  ($\\sqrt{gD}$)")
        ax.grid(alpha=0.3)
        key.axis("off")
        if ax.lines:
            handles, names = ax.get_legend_handles_labels()
            key.legend(handles, names, fontsize=6.5 if len(names) <= 10 else 5.5, ncol=1 if len(names) <= 10 else 2,
                       loc="upper center", frameon=False)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "vx_t.png"), dpi=130, metadata={"Software": None})
    plt.close(fig)
    print(f"wrote {out_dir}/table.md, {out_dir}/parting.md and {out_dir}/vx_t.png")


def write_parting(runs, read_series, out_dir):
    """parting.md: (KE_a − KE_b) / KE_b of two runs from one state at a few early times."""
    by_start = {}
    for r in runs:
        s = read_series(r["name"])
        if s is not None:
            by_start.setdefault((r["angle"], r["state"]), {})[label(r)] = {round(p[0], 6): p[1] for p in s}
    rows = ["| θ, start | a against b | " + " | ".join(f"t = {t}" for t in PARTING_TIMES) + " |",
            "|" + "---|" * (2 + len(PARTING_TIMES))]
    for (angle, state), series in sorted(by_start.items()):
        for a, b in PAIRS:
            if a in series and b in series:
                cells = [f"{(series[a][t] - series[b][t]) / series[b][t]:+.1e}"
                         if t in series[a] and t in series[b] else "–" for t in PARTING_TIMES]
                rows.append(f"| {angle}°, {start_name(state)} | {NAMES[a]} against {NAMES[b]} | " + " | ".join(cells) + " |")
    with open(os.path.join(out_dir, "parting.md"), "w") as f:
        f.write("Relative difference (KE_a − KE_b) / KE_b of the mean translational kinetic energy per grain of two runs "
                "from one state, at times t (sqrt(D/g)), from docs/fidelity/series/ (`python3 -m pipeline.comparison.runner report`).\n\n")
        f.write("\n".join(rows) + "\n")
