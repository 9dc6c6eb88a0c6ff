"""Fig. KineticEnergy: translational kinetic energy vs distance travelled by the grains."""
from common import *

args = arguments(__doc__)
rs = runs(args)
col = colours([a for _, a in rs])
fig, ax = plt.subplots(figsize=(4.5, 3.2))
for run, angle in rs:
    t = table(args, run, "energy.csv")
    keep = t["kinetic_energy"] > 0
    ax.plot(t["distance"][keep], t["kinetic_energy"][keep], color=col[angle], label=angle_label(angle), lw=1)
# The experimental chute of Louge & Keast is 3 m long: 3000 mm / 2.968 mm ≈ 1011 D.
ax.axvline(3000 / 2.968, color="k", ls="--", lw=0.8)
ax.set_xlabel("mean distance travelled along x  ($D$)")
ax.set_ylabel("translational kinetic energy per grain  ($mgD$)")
ax.set_yscale("log")
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
save(fig, args.out)
