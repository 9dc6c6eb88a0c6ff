"""Fig. packfracYZ: packing fraction map averaged over x, (a) a layered and (b) a convective angle."""
from common import *

args = arguments(__doc__)
examples = [r for r in (args.layered, args.convective) if r]
fig, axes = plt.subplots(len(examples), 1, figsize=(7, 2.0 * len(examples)), squeeze=False)
for ax, run, letter in zip(axes[:, 0], examples, "ab"):
    m = table(args, run, "map_yz.csv")
    ny, nz = len(np.unique(m["y"])), len(np.unique(m["z"]))
    nu = m["packing_fraction"].reshape(nz, ny)
    y, z = np.unique(m["y"]), np.unique(m["z"])
    ax.grid(False)  # no grid lines over a map
    im = ax.pcolormesh(y, z, nu, shading="nearest", cmap="magma", vmin=0, vmax=0.8)
    ax.set_ylim(0, map_top(z))
    ax.set_title(f"({letter}) θ = {angle_label(summary(args, run)['angle_deg'][0])}, {summary(args, run)['regime'][2]}", fontsize=8)
    ax.set_ylabel("$z$  ($D$)")
    fig.colorbar(im, ax=ax, label=r"$\nu$")
axes[-1, 0].set_xlabel("$y$  ($D$)")
fig.tight_layout()
save(fig, args.out)
