"""Table μ_W and R: global effective friction on the side walls per angle, ours beside the paper's.

Writes OUT.csv and OUT.md, and OUT.png/OUT.pdf (the table drawn) so that it is a target like the figures.
"""
import tomllib

from common import *

args = arguments(__doc__)
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "published.toml"), "rb") as fh:
    published = {int(k): v for k, v in tomllib.load(fh)["wall_friction"]["values"].items()}
rows = []
for run, angle in runs(args):
    s = summary(args, run)
    rows.append((angle, s["wall_friction"][0], s["wall_friction"][1], published.get(int(round(angle)))))
with open(args.out + ".csv", "w") as f:
    f.write("angle_deg,wall_friction,wall_friction_error,paper\n")
    for a, v, e, p in rows:
        f.write(f"{a:g},{v:.4f},{e:.4f},{'' if p is None else p}\n")
with open(args.out + ".md", "w") as f:
    f.write("| θ | " + " | ".join(f"{a:g}°" for a, *_ in rows) + " |\n")
    f.write("|---|" + "---|" * len(rows) + "\n")
    f.write("| μ̂_W (ours) | " + " | ".join(f"{v:.3f} ± {e:.3f}" for _, v, e, _ in rows) + " |\n")
    f.write("| μ̂_W (paper) | " + " | ".join("–" if p is None else f"{p:.2f}" for *_, p in rows) + " |\n")
fig, ax = plt.subplots(figsize=(1.2 + 0.8 * len(rows), 1.5))
ax.axis("off")
cells = [[f"{v:.3f}±{e:.3f}" for _, v, e, _ in rows], ["–" if p is None else f"{p:.2f}" for *_, p in rows]]
ax.table(cellText=cells, rowLabels=["ours", "paper"], colLabels=[f"{a:g}°" for a, *_ in rows], loc="center")
fig.suptitle(r"global effective wall friction $\hat\mu_W = |F_t|/|F_n|$", fontsize=8, y=0.95)
fig.subplots_adjust(top=0.8)
save(fig, args.out)
