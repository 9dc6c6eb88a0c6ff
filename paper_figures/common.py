"""Shared reading and drawing for the paper's figures: the pipeline's table reader (pipeline/results.py),
one figure writer."""
import argparse
import csv
import math
import os
import tomllib

import matplotlib

# The figures' one table reader; the pipeline package is found from the repository's root (PYTHONPATH,
# which Make sets).
from pipeline.results import read_summary, read_table  # noqa: F401

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({"font.size": 9, "figure.dpi": 150, "axes.grid": True, "grid.alpha": 0.3,
                     "svg.hashsalt": "flatchute"})


def published():
    """data/published.toml: the paper's values and laws."""
    with open(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data", "published.toml"), "rb") as f:
        return tomllib.load(f)


def arguments(description):
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--results", required=True, help="results directory (one analysis directory per run, fits-GROUP/)")
    ap.add_argument("--manifest", required=True, help="manifest.csv of the preset's runs")
    ap.add_argument("--layered", default="", help="run drawn as the layered example")
    ap.add_argument("--convective", default="", help="run drawn as the convective example")
    ap.add_argument("--out", required=True, help="output path without extension (.png and .pdf are written)")
    return ap.parse_args()


def runs(args, group="main"):
    """(name, angle) of the group's runs that have been analysed, by angle."""
    out = []
    with open(args.manifest) as f:
        for row in csv.DictReader(f):
            if row["group"] == group and os.path.exists(os.path.join(args.results, row["name"], "summary.csv")):
                out.append((row["name"], float(row["angle_deg"])))
    return sorted(out, key=lambda r: r[1])


def table(args, run, name):
    return read_table(os.path.join(args.results, run, name))


def summary(args, run):
    return read_summary(os.path.join(args.results, run, "summary.csv"))


def fits(args, group="main"):
    path = os.path.join(args.results, f"fits-{group}")
    return {"parameters": read_summary(os.path.join(path, "fits.csv")),
            "bagnold": read_table(os.path.join(path, "bagnold.csv")),
            "collapse": read_table(os.path.join(path, "collapse.csv")),
            "points": read_table(os.path.join(path, "mu_i_points.csv"))}


def colours(angles):
    cmap = plt.get_cmap("viridis")
    lo, hi = min(angles, default=0), max(angles, default=1)
    return {a: cmap(0.0 if hi == lo else (a - lo) / (hi - lo)) for a in angles}


def angle_label(angle):
    return f"{angle:g}°"


def map_top(z):
    """The top of a (y, z) map's plot (D): 14 D, or the map's own top (the analysis writes a map up to
    the first empty row of cells above the flow), whichever is lower."""
    return min(14.0, z[-1] + 0.5 * (z[1] - z[0]) if len(z) > 1 else 14.0)


def save(fig, out):
    """PNG and PDF without creation dates: reruns give the same bytes."""
    fig.savefig(out + ".png", metadata={"Software": None})
    fig.savefig(out + ".pdf", metadata={"CreationDate": None, "ModDate": None})
    plt.close(fig)


def readable_log(axis):
    """A log axis (ax.xaxis, ax.yaxis, or a colour bar's) labelled at 1, 2 and 5 of each decade in plain
    numbers: a range within one decade would otherwise show a single label."""
    axis.set_major_locator(matplotlib.ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def quiver_with_key(ax, x, y, u, v, colour="w", where=(0.86, 1.04)):
    """Arrows of (u, v) with a key: an arrow of a round speed near the largest ones, labelled in sqrt(gD)."""
    speed = np.hypot(u, v)
    top = np.nanpercentile(speed, 95) if np.isfinite(speed).any() else 1.0
    key = float(f"{top:.0e}") if top > 0 else 1.0
    q = ax.quiver(x, y, u, v, color=colour, width=0.002, scale=20 * key, scale_units="width")
    ax.quiverkey(q, where[0], where[1], key, f"{key:g} $\\sqrt{{gD}}$", labelpos="E", coordinates="axes",
                 color="k", fontproperties={"size": 7})
    return q


def yz_map(fig, ax, args, run, field, label, cmap, norm=None, whole_height=False):
    """RUN's x-averaged (y, z) map of `field` (where the flow is: ν > 0.05) with its secondary flow
    (v_y, v_z) as arrows every 1 D in z and 1.5 D in y, and a colour bar; up to 14 D (map_top), or
    with `whole_height` to a grain above the flow's top (a thick flow, H̃ = 20)."""
    m = table(args, run, "map_yz.csv")
    y, z = np.unique(m["y"]), np.unique(m["z"])
    shape = (len(z), len(y))
    dense = m["packing_fraction"].reshape(shape) > 0.05
    ax.grid(False)  # no grid lines over a map
    im = ax.pcolormesh(y, z, np.where(dense, m[field].reshape(shape), np.nan), shading="nearest", cmap=cmap, norm=norm)
    s = (slice(None, None, 4), slice(None, None, 6))
    Y, Z = np.meshgrid(y, z)
    quiver_with_key(ax, Y[s], Z[s], np.where(dense, m["vy"].reshape(shape), np.nan)[s],
                    np.where(dense, m["vz"].reshape(shape), np.nan)[s])
    ax.set_ylim(0, z[dense.any(axis=1)].max() + 1 if whole_height and dense.any() else map_top(z))
    ax.set_ylabel("$z$  ($D$)")
    bar = fig.colorbar(im, ax=ax, label=label)
    if isinstance(norm, matplotlib.colors.LogNorm):
        readable_log(bar.ax.yaxis)
    return im


def finite(x):
    return x is not None and math.isfinite(x)


def per_angle(args, table_name, x, y, xlabel, ylabel, size=(4.5, 3.5), legend_columns=1, setup=None, each=None,
              draw_stopped=False, keep=None):
    """The figures with one curve per angle: column `x` against column `y` of each run's table.

    `each(ax, run, angle, colour)` adds per-run extras; `setup(ax)` the axes' own (limits, scales, lines);
    `keep(table)` the rows to draw (a boolean array). Runs at rest are left out, and named in the
    legend; `draw_stopped`: drawn grey, labelled "at rest".
    """
    rs, stopped = flowing_runs(args)
    col = colours([a for _, a in rs])
    fig, ax = plt.subplots(figsize=size)
    if draw_stopped:
        for run, angle in runs(args):
            if angle in stopped:
                t = table(args, run, table_name)
                ax.plot(t[x], t[y], color="0.6", lw=1, ls=":", label=f"{angle_label(angle)} (at rest)")
        stopped = []
    for run, angle in rs:
        t = table(args, run, table_name)
        # Gaps stay gaps (NaN breaks the line): joining across them drew stray straight segments.
        gap = ~(np.isfinite(t[x]) & np.isfinite(t[y]) & (keep(t) if keep else True))
        ax.plot(np.where(gap, np.nan, t[x]), np.where(gap, np.nan, t[y]), color=col[angle], label=angle_label(angle), lw=1)
        if each:
            each(ax, run, angle, col[angle])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if setup:
        setup(ax)
    ax.legend(fontsize=7, ncol=legend_columns, title=stopped_note(stopped), title_fontsize=6)
    fig.tight_layout()
    save(fig, args.out)


def flowing_runs(args, group="main"):
    """The group's runs that flow, and the angles of those that stopped (left out of the per-angle
    figures: a pile at rest is no profile of a flow, and its near-zero values stretch the axes)."""
    rs = runs(args, group)
    stopped = [a for run, a in rs if summary(args, run)["regime"][2] == "stopped"]
    return [(run, a) for run, a in rs if a not in stopped], stopped


def stopped_note(stopped):
    return f"at rest, not drawn: {', '.join(angle_label(a) for a in stopped)}" if stopped else None
