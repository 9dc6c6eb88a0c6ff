"""Fig. Pbase: normalised pressure from each contact with the base, smoothed over ±1D in y."""
from common import *

args = arguments(__doc__)
rs = runs(args)
col = colours([a for _, a in rs])
fig, ax = plt.subplots(figsize=(4.5, 3.2))
for run, angle in rs:
    t = table(args, run, "profile_y.csv")
    ax.plot(t["base_y"], t["base_pressure"], color=col[angle], label=angle_label(angle), lw=1)
ax.set_xlabel("$y$  ($D$)")
ax.set_ylabel(r"$P_B(y)$, mean normalised to $\tilde H$")
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
save(fig, args.out)
