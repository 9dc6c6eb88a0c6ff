"""Fig. temperatureZ: vertical profile of the granular temperature averaged over y, with the basal points."""
from common import *

args = arguments(__doc__)
rs = runs(args)
col = colours([a for _, a in rs])
fig, ax = plt.subplots(figsize=(4.5, 3.5))
for run, angle in rs:
    t, s = table(args, run, "profile_z.csv"), summary(args, run)
    ax.plot(t["temperature"], t["z"], color=col[angle], label=angle_label(angle), lw=1)
    # The basal layer's T, drawn at the height of its grains' centres (about D/2).
    ax.errorbar([s["basal_temperature"][0]], [0.5], xerr=[s["basal_temperature"][1]], fmt="o", ms=4, color=col[angle])
ax.set_xlabel("granular temperature $T$  ($gD$)")
ax.set_ylabel("$z$  ($D$)")
ax.set_xscale("log")
ax.set_ylim(0, 15)
ax.legend(fontsize=7)
fig.tight_layout()
save(fig, args.out)
