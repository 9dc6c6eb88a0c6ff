"""Fig. Bagnold_collapse: every angle's velocity profile on the one master curve of Bagnold's law; inset:
the sliding velocities V_s vs tan θ (measured at z0 and fitted)."""
from common import *

args = arguments(__doc__)
f = fits(args)
c, b = f["collapse"], f["bagnold"]
angles = sorted(set(c["angle_deg"]))
col = colours(angles)
h_prime = dict(zip(b["angle_deg"], b["h_prime"]))
fig, ax = plt.subplots(figsize=(4.5, 3.5))
# V'_x = A (H'^{3/2} − (H' − z')^{3/2}): divided by A H'^{3/2}, against z'/H', every profile is
# 1 − (1 − ζ)^{3/2}, whatever its angle and height.
for angle in angles:
    k = c["angle_deg"] == angle
    h = h_prime[angle]
    ax.plot(c["z_prime"][k] / h, c["v_over_A"][k] / h ** 1.5, "o", ms=2.5, color=col[angle], label=angle_label(angle))
zeta = np.linspace(0, 1, 101)
ax.plot(zeta, 1 - (1 - zeta) ** 1.5, "k-", lw=1, label="Bagnold")
ax.set_xlabel(r"$z'/H' = (z - z_0)/(H_p - z_0)$")
ax.set_ylabel(r"$V'_x / (A H'^{3/2})$")
ax.legend(fontsize=6, loc="upper left", ncol=2)
inset = ax.inset_axes([0.62, 0.14, 0.34, 0.34])
tan = np.tan(np.radians(b["angle_deg"]))
inset.errorbar(tan, b["sliding_velocity_measured"], yerr=b["sliding_velocity_measured_error"], fmt="o", ms=3,
               label=r"$v_x(z_0)$")
inset.errorbar(tan, b["sliding_velocity_fit"], yerr=b["sliding_velocity_fit_error"], fmt="x", ms=4, label="fit")
inset.set_xlabel(r"$\tan\theta$", fontsize=6, labelpad=1)
inset.set_ylabel(r"$V_s$ ($\sqrt{gD}$)", fontsize=6, labelpad=1)
inset.tick_params(labelsize=5)
inset.legend(fontsize=5)
fig.tight_layout()
save(fig, args.out)
