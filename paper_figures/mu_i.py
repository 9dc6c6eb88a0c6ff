"""Fig. muI: (a) effective friction μ and (b) bulk packing fraction vs <I>, both branches with our fits and the
paper's laws (dashed), each point on the branch the fits put it on."""
from common import *

args = arguments(__doc__)
# The paper's two laws (μ_s, μ_2, I_0), drawn beside our fits: data/published.toml's.
PAPER_LAWS = {name: (law["mu_s"], law["mu_2"], law["I_0"]) for name, law in published()["mu_i"].items()
              if name in ("convective", "unidirectional")}
f = fits(args)
p, par = f["points"], f["parameters"]
fig, (a, b) = plt.subplots(1, 2, figsize=(7, 3.0))
styles = {0: ("o", "C0", "unidirectional"), 1: ("s", "C3", "convective")}
for branch, (marker, colour, name) in styles.items():
    k = p["branch"] == branch
    if not k.any():
        continue  # a branch without a run is not in the legend
    a.errorbar(p["inertial_number"][k], p["effective_friction"][k], xerr=p["inertial_number_error"][k],
               yerr=p["effective_friction_error"][k], fmt=marker, color=colour, ms=4, label=name)
    b.errorbar(p["inertial_number"][k], p["packing_fraction"][k], xerr=p["inertial_number_error"][k],
               yerr=p["packing_fraction_error"][k], fmt=marker, color=colour, ms=4, label=name)
    i = np.linspace(max(1e-3, 0.8 * p["inertial_number"][k].min()), 1.2 * p["inertial_number"][k].max(), 100)
    mu_s, mu_2, i_0 = (par.get(f"{name}.{q}", (np.nan,))[0] for q in ("mu_s", "mu_2", "I_0"))
    if all(map(finite, (mu_s, mu_2, i_0))):
        a.plot(i, mu_s + (mu_2 - mu_s) / (1 + i_0 / i), "-", color=colour, lw=0.8, label=f"{name}: our fit")
    law = PAPER_LAWS[name]
    a.plot(i, law[0] + (law[1] - law[0]) / (1 + law[2] / i), "--", color=colour, lw=0.8,
           label=f"{name}: the paper's ({law[0]:g}, {law[1]:g}, {law[2]:g})")
    c0, c1 = (par.get(f"{name}.{q}", (np.nan,))[0] for q in ("nu_intercept", "nu_slope"))
    if finite(c0) and finite(c1):
        b.plot(i, c0 + c1 * i, "k-", lw=0.7)
for angle, i, mu in zip(p["angle_deg"], p["inertial_number"], p["effective_friction"]):
    if finite(i) and finite(mu):
        a.annotate(angle_label(angle), (i, mu), fontsize=6, xytext=(3, 3), textcoords="offset points")
a.set_xlabel(r"$\langle I \rangle$")
a.set_ylabel(r"$\mu = \tan\theta - \hat\mu_W (H_p - z_0)/W$")
a.set_title("(a)", fontsize=8)
b.set_xlabel(r"$\langle I \rangle$")
b.set_ylabel(r"$\bar\nu$")
b.set_title("(b)", fontsize=8)
a.legend(fontsize=5)
fig.tight_layout()
save(fig, args.out)
