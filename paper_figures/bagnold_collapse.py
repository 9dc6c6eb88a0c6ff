"""Fig. Bagnold_collapse: Bagnold velocity profile collapse; inset: sliding velocities V_s vs tan θ."""
from common import *

args = arguments(__doc__)
f = fits(args)
c, b = f["collapse"], f["bagnold"]
angles = sorted(set(c["angle_deg"]))
col = colours(angles)
fig, ax = plt.subplots(figsize=(4.5, 3.5))
for angle in angles:
    k = c["angle_deg"] == angle
    ax.plot(c["z_prime"][k], c["v_over_A"][k], "o", ms=2.5, color=col[angle], label=angle_label(angle))
for angle in angles:  # the theoretical curve H'^{3/2} - (H' - z')^{3/2} of each run
    k = c["angle_deg"] == angle
    ax.plot(c["z_prime"][k], c["shape"][k], "-", color="k", lw=0.6)
ax.set_xlabel(r"$z' = (z - z_0)/D$")
ax.set_ylabel(r"$V'_x / A = (V_x - V_s) / (A\sqrt{gD})$")
ax.legend(fontsize=7, loc="lower right")
inset = ax.inset_axes([0.12, 0.55, 0.33, 0.33])
tan = np.tan(np.radians(b["angle_deg"]))
inset.errorbar(tan, b["sliding_velocity_measured"], yerr=b["sliding_velocity_measured_error"], fmt="o", ms=3,
               label=r"$v_x(z_0)$")
inset.errorbar(tan, b["sliding_velocity_fit"], yerr=b["sliding_velocity_fit_error"], fmt="x", ms=4, label="fit")
inset.set_xlabel(r"$\tan\theta$", fontsize=7)
inset.set_ylabel(r"$V_s$ ($\sqrt{gD}$)", fontsize=7)
inset.tick_params(labelsize=6)
inset.legend(fontsize=6)
fig.tight_layout()
save(fig, args.out)
