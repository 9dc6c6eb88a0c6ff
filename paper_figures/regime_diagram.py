"""Regime diagram: the measures the labels come from, against θ (docs/analysis.md, "Regime labels").

Top: the roll pair's amplitude (> 0: up along the walls, the paper's orientation) with its block
error, and the band it must leave to count (± roll_threshold block errors, 99 % two-sided). Bottom: the bulk's layering amplitude and the 0.02 threshold.
Markers are coloured by each run's label.
"""
from common import *

LABELS = {"convective": "tab:red", "oscillating": "tab:orange", "unidirectional-layered": "tab:blue",
          "unidirectional": "tab:cyan", "stopped": "0.5"}

args = arguments(__doc__)
rs = runs(args)
fig, (top, bottom) = plt.subplots(2, 1, figsize=(4.5, 4.6), sharex=True)
seen = set()
for run, angle in rs:
    s = summary(args, run)
    label = s["regime"][2]
    colour = LABELS.get(label, "k")
    kw = {"color": colour, "label": label if label not in seen else None}
    seen.add(label)
    amplitude, error = s["roll_amplitude"][0], s["roll_amplitude"][1]
    top.errorbar([angle], [amplitude], yerr=[error if finite(error) else 0], fmt="o", ms=5, capsize=2, **kw)
    if finite(error) and "roll_threshold" in s:
        band = s["roll_threshold"][0] * error
        top.fill_between([angle - 0.3, angle + 0.3], [-band] * 2, [band] * 2, color=colour, alpha=0.2, lw=0)
    bottom.errorbar([angle], [s["layering"][0]], yerr=[s["layering"][1] if finite(s["layering"][1]) else 0],
                    fmt="s", ms=5, capsize=2, color=colour)
top.axhline(0, color="k", lw=0.6)
top.set_ylabel("roll-pair amplitude  ($\\sqrt{gD}$)")
top.legend(fontsize=7, loc="upper left")
bottom.axhline(0.02, color="k", lw=0.8, ls="--")
bottom.set_ylabel("bulk layering of $\\nu(z)$")
bottom.set_xlabel("inclination θ  (°)")
top.set_title("shaded: a roll pair inside does not count; dashed: the layering threshold", fontsize=7)
fig.tight_layout()
save(fig, args.out)
