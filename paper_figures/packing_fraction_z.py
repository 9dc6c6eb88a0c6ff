"""Fig. PackingFractionZ: packing fraction (smoothed over ±0.5D in z) for each angle."""
from common import *

args = arguments(__doc__)
rs = runs(args)
col = colours([a for _, a in rs])
fig, ax = plt.subplots(figsize=(4.5, 3.5))
for run, angle in rs:
    t = table(args, run, "profile_z.csv")
    ax.plot(t["packing_fraction_smoothed"], t["z"], color=col[angle], label=angle_label(angle), lw=1)
ax.set_xlabel(r"packing fraction $\nu$")
ax.set_ylabel("$z$  ($D$)")
ax.set_ylim(0, 15)
ax.legend(fontsize=7)
fig.tight_layout()
save(fig, args.out)
