"""Fig. P_Hp: vertical profiles of the pressure with the hydrostatic fits; inset H_p and H_v vs θ."""
from common import *

args = arguments(__doc__)
rs, stopped = flowing_runs(args)
col = colours([a for _, a in rs])
fig, ax = plt.subplots(figsize=(4.5, 3.5))
angles, hp, hpe, hv = [], [], [], []
for run, angle in rs:
    t, s = table(args, run, "profile_z.csv"), summary(args, run)
    ax.plot(t["pressure_normalised"], t["z"], color=col[angle], label=angle_label(angle), lw=1)
    h, nu = s["hydrostatic_height"][0], s["hydrostatic_packing_fraction"][0]
    if finite(h) and finite(nu):
        z = np.linspace(1.5, h, 20)
        ax.plot(nu * (h - z), z, color=col[angle], ls="--", lw=0.7)
    angles.append(angle), hp.append(h), hpe.append(s["hydrostatic_height"][1]), hv.append(s["velocity_max_height"][0])
ax.set_xlabel(r"$P(z)/(\rho_g g \cos\theta)$, normalised to $\tilde H$ at the base  ($D$)")
ax.set_ylabel("$z$  ($D$)")
ax.set_ylim(0, 15)
ax.legend(fontsize=7, loc="upper right", title=stopped_note(stopped), title_fontsize=6)
inset = ax.inset_axes([0.45, 0.42, 0.3, 0.3])
inset.errorbar(angles, hp, yerr=hpe, fmt="o-", ms=3, label="$H_p$")
inset.plot(angles, hv, "s-", ms=3, label="$H_v$")
inset.set_xlabel("θ (°)", fontsize=7)
inset.set_ylabel("height ($D$)", fontsize=7)
inset.tick_params(labelsize=6)
inset.legend(fontsize=6)
fig.tight_layout()
save(fig, args.out)
