"""Fig. I(z): vertical profile of the inertial number I(z) = |<γ̇>(z)| D / sqrt(P(z)/ρ_g)."""
from common import *

args = arguments(__doc__)
rs = runs(args)
col = colours([a for _, a in rs])
fig, ax = plt.subplots(figsize=(4.5, 3.5))
for run, angle in rs:
    t, s = table(args, run, "profile_z.csv"), summary(args, run)
    ax.plot(t["inertial_number"], t["z"], color=col[angle], label=angle_label(angle), lw=1)
    ax.axvline(s["mean_inertial_number"][0], color=col[angle], ls=":", lw=0.7)
ax.axhspan(1.5, 6.5, color="0.9", zorder=0)
ax.set_xlabel("inertial number $I$")
ax.set_ylabel("$z$  ($D$)")
ax.set_ylim(0, 12)
ax.set_xlim(left=0)
ax.legend(fontsize=7)
fig.tight_layout()
save(fig, args.out)
