"""Fig. A/I: fit quality of the theoretical Bagnold profile for each angle, A / A_pred with A_pred = (2/3)<I> sqrt(ν cos θ)."""
from common import *

args = arguments(__doc__)
b = fits(args)["bagnold"]
fig, ax = plt.subplots(figsize=(4.5, 3.0))
ax.errorbar(b["angle_deg"], b["A_ratio"], yerr=b["A_ratio_error"], fmt="o", ms=4)
ax.axhline(1.0, color="k", lw=0.8)
ax.axhspan(0.95, 1.05, color="0.85", zorder=0, label="±5 % (paper)")
ax.set_xlabel("θ (°)")
ax.set_ylabel(r"$A(\theta) / A_{pred}$")
ax.legend(fontsize=7)
fig.tight_layout()
save(fig, args.out)
