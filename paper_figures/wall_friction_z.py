"""Fig. muW: friction coefficient profile on the side walls for each angle."""
from common import *

args = arguments(__doc__)
rs = runs(args)
col = colours([a for _, a in rs])
fig, ax = plt.subplots(figsize=(4.5, 3.5))
for run, angle in rs:
    t = table(args, run, "wall_z.csv")
    ax.plot(t["wall_friction"], t["z"], color=col[angle], label=angle_label(angle), lw=1)
ax.axvline(0.596, color="k", ls=":", lw=0.8)
ax.set_xlabel(r"$\mu_W(z) = |f_t(z)| / |f_n(z)|$")
ax.set_ylabel("$z$  ($D$)")
ax.set_ylim(0, 15)
ax.legend(fontsize=7)
fig.tight_layout()
save(fig, args.out)
