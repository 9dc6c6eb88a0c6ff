"""The local order of the committed runs simulated here (data/results/local-order.csv, docs/analysis.md
"Local order"): (a) the interior crystal-like fraction and (b) the mean q6 against time, each run a line,
coloured by its angle; the ±0.7 % polydispersity runs drawn thick. A stopped run's pile is its last point.
"""
import argparse

from common import plt, save
from pipeline.results import records

ap = argparse.ArgumentParser(description=__doc__)
ap.add_argument("--table", required=True, help="data/results/local-order.csv")
ap.add_argument("--manifest", nargs="+", required=True, help="the presets' manifest.csv (each run's angle and group)")
ap.add_argument("--out", required=True, help="output path without extension (.png and .pdf are written)")
args = ap.parse_args()

angle = {r["name"]: float(r["angle_deg"]) for path in args.manifest for r in records(path)}
runs = {}
for r in records(args.table):
    runs.setdefault(r["run"], []).append((float(r["time"]), float(r["interior_crystal_fraction"]), float(r["q6"])))
missing = sorted(set(runs) - set(angle))
if missing:
    raise SystemExit(f"error: {', '.join(missing)}: in {args.table} but in no manifest given")

angles = sorted({angle[n] for n in runs})
colour = {a: plt.cm.viridis(k / max(1, len(angles) - 1)) for k, a in enumerate(angles)}
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
for name in sorted(runs, key=lambda n: (angle[n], n)):
    t, crystal, q6 = zip(*sorted(runs[name]))
    low = name.startswith("poly007")
    style = dict(color=colour[angle[name]], lw=2.4 if low else 1.0, marker="o", ms=3 if low else 2,
                 label=f"{name} ({angle[name]:g}°{', ±0.7 %' if low else ''})")
    a.plot(t, crystal, **style)
    b.plot(t, q6, **style)
a.set(xlabel="t (sqrt(D/g))", ylabel="interior crystal-like fraction", ylim=(-0.02, 1))
b.set(xlabel="t (sqrt(D/g))", ylabel="mean q6")
a.set_title("(a) grains with ≥ 7 solid-like bonds (d6 > 0.7)", fontsize=9)
b.set_title("(b) Steinhardt q6 (fcc 0.575, hcp 0.485)", fontsize=9)
b.legend(fontsize=6.5, loc="upper right", ncol=2)
fig.tight_layout()
save(fig, args.out)
