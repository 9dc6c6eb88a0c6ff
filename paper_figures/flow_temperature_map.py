"""Fig. Flow_and_T: transverse velocity field (v_y, v_z) over the granular temperature map, averaged over time and x."""
from common import *

args = arguments(__doc__)
examples = [r for r in (args.layered, args.convective) if r]
fig, axes = plt.subplots(len(examples), 1, figsize=(7, 2.2 * len(examples)), squeeze=False)
for ax, run, letter in zip(axes[:, 0], examples, "ab"):
    yz_map(fig, ax, args, run, "temperature", "$T$ ($gD$)", "inferno", matplotlib.colors.LogNorm())
    s_run = summary(args, run)
    ax.set_title(f"({letter}) θ = {angle_label(s_run['angle_deg'][0])}, {s_run['regime'][2]}", fontsize=8)
axes[-1, 0].set_xlabel("$y$  ($D$)")
fig.tight_layout()
save(fig, args.out)
