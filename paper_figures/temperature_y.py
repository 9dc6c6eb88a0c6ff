"""Fig. temperatureY: transverse profile of the granular temperature at the flat base, smoothed over ±2.5D."""
from common import *

args = arguments(__doc__)
rs = runs(args)
col = colours([a for _, a in rs])
fig, ax = plt.subplots(figsize=(4.5, 3.2))
for run, angle in rs:
    t = table(args, run, "profile_y.csv")
    ax.plot(t["y"], t["temperature_base"], color=col[angle], label=angle_label(angle), lw=1)
ax.set_xlabel("$y$  ($D$)")
ax.set_ylabel("basal-layer temperature $T$  ($gD$)")
ax.set_yscale("log")
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
save(fig, args.out)
