"""Fig. Flow_and_T: transverse velocity field (v_y, v_z) over the granular temperature map, averaged over time and x."""
from common import *

args = arguments(__doc__)
examples = [r for r in (args.layered, args.convective) if r]
fig, axes = plt.subplots(len(examples), 1, figsize=(7, 2.2 * len(examples)), squeeze=False)
for ax, run, letter in zip(axes[:, 0], examples, "ab"):
    m = table(args, run, "map_yz.csv")
    y, z = np.unique(m["y"]), np.unique(m["z"])
    shape = (len(z), len(y))
    T = np.where(m["packing_fraction"] > 0.05, m["temperature"], np.nan).reshape(shape)
    ax.grid(False)  # no grid lines over a map
    im = ax.pcolormesh(y, z, T, shading="nearest", cmap="inferno", norm=matplotlib.colors.LogNorm())
    vy, vz = m["vy"].reshape(shape), m["vz"].reshape(shape)
    dense = m["packing_fraction"].reshape(shape) > 0.05
    s = (slice(None, None, 4), slice(None, None, 6))  # every 1 D in z, 1.5 D in y
    Y, Z = np.meshgrid(y, z)
    quiver_with_key(ax, Y[s], Z[s], np.where(dense, vy, np.nan)[s], np.where(dense, vz, np.nan)[s])
    ax.set_ylim(0, map_top(z))
    s_run = summary(args, run)
    ax.set_title(f"({letter}) θ = {angle_label(s_run['angle_deg'][0])}, {s_run['regime'][2]}", fontsize=8)
    ax.set_ylabel("$z$  ($D$)")
    readable_log(fig.colorbar(im, ax=ax, label="$T$ ($gD$)").ax.yaxis)
axes[-1, 0].set_xlabel("$y$  ($D$)")
fig.tight_layout()
save(fig, args.out)
