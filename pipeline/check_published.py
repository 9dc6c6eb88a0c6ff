#!/usr/bin/python3
"""Compare every number the paper states (data/published.toml) with ours; print one table.

Each row: quantity, paper, ours (± error), tolerance, and pass / FAIL / missing (no run of the preset
measures it yet) / untested (the preset has no run for it: the row names the run it would need).
Exits 1 when a row fails, 0 otherwise.
"""
import argparse
import math
import os
import sys
import tomllib

from onset import onset
from results import Results

ap = argparse.ArgumentParser(description=__doc__)
ap.add_argument("--results", required=True)
ap.add_argument("--manifest", required=True)
ap.add_argument("--published", required=True)
ap.add_argument("--markdown", help="also write the table as Markdown there, each FAIL with its explanation")
ap.add_argument("--explanations", help="TOML: [fail] \"quantity\" = \"what was measured that explains the FAIL\"")
args = ap.parse_args()
with open(args.published, "rb") as f:
    pub = tomllib.load(f)
res = Results(args.results, args.manifest)
rows = []


def fmt(x, e=None):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if isinstance(x, str):
        return x
    s = f"{x:.4g}"
    return s + (f" ± {e:.2g}" if e is not None and math.isfinite(e) and e > 0 else "")


def row(quantity, paper, ours, ours_error, tolerance, ok, status=None):
    status = status or ("missing" if ok is None else ("pass" if ok else "FAIL"))
    rows.append((quantity, fmt(paper), fmt(ours, ours_error), tolerance, status))


def flowing(s):
    return s["regime"][2] != "stopped"


def theta_min_row(quantity, runs, paper, low, high, tolerance):
    """θ_min of a sweep, or the bound it gives (pipeline/onset.py): a bound outside the paper's range
    FAILs; one that overlaps it is not testable by the preset, and the row names the run that would be."""
    o = onset([(a, flowing(s)) for _, _, a, s in runs])
    ok = None if o is None else o.verdict(low, high, tolerance)
    undecided = ok is None and o is not None
    ours = None if o is None else o.text() + (f" (deciding it needs {o.deciding_run()})" if undecided else "")
    row(quantity, paper, ours, None, f"±{tolerance}", ok, status="untested" if undecided else None)


main = res.group("main")
by_angle = {round(a): s for _, _, a, s in main}

t = pub["theta_min"]
theta_min_row("θ_min, side walls (°)", main, t["value"], t["value"], t["value"], t["tolerance"])

reg = pub["regimes"]
# The paper's unidirectional flows are layered ("grains form ordered layers"): that is the label asked for.
for label, angles in (("unidirectional-layered", reg["unidirectional"]), ("oscillating", reg["oscillating"]),
                      ("convective", reg["convective"])):
    for a in angles:
        s = by_angle.get(a)
        ours = None if s is None else s["regime"][2]
        if label == "oscillating":  # ≈ 18° (±1°): some run within a degree oscillates
            near = [by_angle[b]["regime"][2] for b in (a - 1, a, a + 1) if b in by_angle]
            ok = None if s is None else "oscillating" in near
        else:
            ok = None if s is None else ours == label
        row(f"regime at {a}°", label, ours, None, "label (±1° for oscillating)", ok)

uni = [s for _, _, _, s in main if s["regime"][2].startswith("unidirectional")]
n = pub["nu_unidirectional"]
if uni:
    nu = sum(s["bulk_packing_fraction"][0] for s in uni) / len(uni)
    row("ν̄, unidirectional bulk", n["value"], nu, None, f"±{n['tolerance']}", abs(nu - n["value"]) <= n["tolerance"])
else:
    row("ν̄, unidirectional bulk", n["value"], None, None, f"±{n['tolerance']}", None)

w = pub["wall_friction"]
for a_text, value in w["values"].items():
    s = by_angle.get(int(a_text))
    ours, err = (None, None) if s is None else s["wall_friction"][:2]
    row(f"μ̂_W at {a_text}°", value, ours, err, f"±{w['tolerance']}", None if ours is None else abs(ours - value) <= w["tolerance"])

ratios = [s["wall_friction_ratio"][0] for _, _, _, s in main if flowing(s) and math.isfinite(s["wall_friction_ratio"][0])]
m = pub["wall_friction_ratio"]["maximum"]
row("max μ̂_W H_p/W", f"≤ {m}", max(ratios) if ratios else None, None, "upper bound", None if not ratios else max(ratios) <= m)

fits = res.fits("main")
b = pub["bagnold_ratio"]
try:
    import csv
    with open(os.path.join(args.results, "fits-main", "bagnold.csv")) as f:
        ratios = [float(r["A_ratio"]) for r in csv.DictReader(line for line in f if not line.startswith("#"))]
except FileNotFoundError:
    ratios = []
worst = max((abs(x - 1) for x in ratios if math.isfinite(x)), default=None)
row("worst |A/A_pred − 1|", f"≤ {b['tolerance']}", worst, None, "upper bound", None if worst is None else worst <= b["tolerance"])

for branch in ("convective", "unidirectional"):
    p = pub["mu_i"][branch]
    for q in ("mu_s", "mu_2", "I_0"):
        v = fits.get(f"{branch}.{q}")
        ours, err = (None, None) if v is None else v[:2]
        tol = p["tolerance"][q]
        ok = None if ours is None or not math.isfinite(ours) else abs(ours - p[q]) <= tol
        row(f"μ(I) {branch} {q}", p[q], ours, err, f"±{tol}", ok)

d = pub["deviator"]["maximum"]
devs = [s["deviator_relative_difference"][0] for _, _, _, s in main if flowing(s)]
row("max |γ̇| vs deviator", f"< {d}", max(devs) if devs else None, None, "upper bound", None if not devs else max(devs) < d)

k = pub["kinetic_energy_high_angles"]
for a in k["angles"]:
    s = by_angle.get(a)
    ours, err = (None, None) if s is None else s["kinetic_energy"][:2]
    row(f"kinetic energy at {a}° (mgD)", k["value"], ours, err, f"±{int(100 * k['relative_tolerance'])} %",
        None if ours is None else abs(ours / k["value"] - 1) <= k["relative_tolerance"])

bp = pub["bumpy"]
bumpy = res.group("bumpy")
theta_min_row("θ_min, bumpy base (°)", bumpy, bp["theta_min"], bp["theta_min"], bp["theta_min"], bp["tolerance"])
fl = [s["kinetic_energy"][0] for _, _, _, s in bumpy if flowing(s)]
ke = sum(fl) / len(fl) if fl else None
row("kinetic energy, bumpy base (mgD)", bp["kinetic_energy"], ke, None, f"×/÷ {bp['factor']}",
    None if ke is None else 1 / bp["factor"] <= ke / bp["kinetic_energy"] <= bp["factor"])

py = pub["periodic_y"]
theta_min_row("θ_min, periodic y (°)", res.group("periodic_y"), f"{py['theta_min_low']:g}–{py['theta_min_high']:g}",
              py["theta_min_low"], py["theta_min_high"], py["tolerance"])

# The variant runs' claims: what each group's runs must show at the angles the claim lists.
CLAIM_TESTS = {
    "unidirectional": ("unidirectional-layered", lambda s, c: s["regime"][2] == "unidirectional-layered",
                       lambda s: s["regime"][2]),
    "not_unidirectional": ("flowing, not unidirectional", lambda s, c: flowing(s) and not s["regime"][2].startswith("unidirectional"),
                           lambda s: s["regime"][2]),
    "rolls": ("a roll pair", lambda s, c: s["rolls_present"][0] == 1, lambda s: f"rolls {s['roll_amplitude'][0]:.3g}"),
    "no_rolls": ("flowing, no roll pair", lambda s, c: flowing(s) and s["rolls_present"][0] == 0,
                 lambda s: f"{s['regime'][2]}, rolls {s['roll_amplitude'][0]:.3g}"),
    "stopped": ("at rest", lambda s, c: not flowing(s), lambda s: f"{s['regime'][2]}, {s['kinetic_energy'][0]:.3g} mgD"),
    "dilute": ("dilute", lambda s, c: s["bulk_packing_fraction"][0] < c["dilute_below"],
               lambda s: f"ν̄ {s['bulk_packing_fraction'][0]:.3g}"),
}
for name, claim in pub["claims"].items():
    runs = {round(a): s for _, _, a, s in res.group(claim["group"])}
    for test, (expected, passes, shown) in CLAIM_TESTS.items():
        for a in claim.get(test, []):
            s = runs.get(a)
            tolerance = f"ν̄ < {claim['dilute_below']}" if test == "dilute" else "label"
            row(f"{claim['group']} at {a}°: {expected}", expected, None if s is None else shown(s), None, tolerance,
                None if s is None else passes(s, claim))
    if "untested" in claim:
        row(f"{claim['group']}: not tested by the preset", "", claim["untested"], None, "", None, status="untested")


def repository_path(path):
    """PATH as seen from the repository's root when it lies inside it: the committed table must not
    depend on where the checkout is (make campaign-commit passes absolute paths)."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    relative = os.path.relpath(os.path.abspath(path), root)
    return path if relative.startswith("..") else relative


def write_markdown(path, counts):
    """The table for people checking the numbers: each FAIL with the measured sentences that explain it."""
    why = {}
    if args.explanations:
        with open(args.explanations, "rb") as f:
            why = tomllib.load(f).get("fail", {})
    unexplained = [r[0] for r in rows if r[4] == "FAIL" and r[0] not in why]
    with open(path + ".tmp", "w") as f:
        f.write(f"# The paper's numbers against ours ({repository_path(args.results)})\n\n")
        f.write("Written by `make check-published` (`pipeline/check_published.py`, the paper's values and tolerances "
                "in `data/published.toml`). Units: degrees, mgD, sqrt(gD); the errors are the spread of the "
                "averaging window's blocks (standard error).\n\n")
        f.write(f"**{counts['pass']} pass, {counts['FAIL']} FAIL, {counts['missing']} missing (no run of the preset "
                f"has measured it yet), {counts['untested']} not testable by the preset.**\n\n")
        f.write("| quantity | paper | ours (± error) | tolerance | status | why (measured) |\n|---|---|---|---|---|---|\n")
        for quantity, paper, ours, tolerance, status in rows:
            note = why.get(quantity, "no explanation yet") if status == "FAIL" else ""
            cells = [quantity, paper, ours, tolerance, f"**{status}**" if status == "FAIL" else status, note]
            f.write("| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |\n")
        if unexplained:
            f.write(f"\n{len(unexplained)} FAIL without an explanation yet: {', '.join(unexplained)}.\n")
    os.replace(path + ".tmp", path)


widths = [max(len(str(r[i])) for r in rows + [("quantity", "paper", "ours", "tolerance", "status")]) for i in range(5)]
header = ("quantity", "paper", "ours (± error)", "tolerance", "status")
print("  ".join(h.ljust(wd) for h, wd in zip(header, widths)))
for r in rows:
    print("  ".join(str(c).ljust(wd) for c, wd in zip(r, widths)))
counts = {s: sum(1 for r in rows if r[4] == s) for s in ("pass", "FAIL", "missing", "untested")}
print(f"\n{counts['pass']} pass, {counts['FAIL']} fail, {counts['missing']} missing, {counts['untested']} not testable "
      f"by the preset (results: {args.results})")
if args.markdown:
    write_markdown(args.markdown, counts)
    print(f"written: {args.markdown}")
sys.exit(1 if counts["FAIL"] else 0)
