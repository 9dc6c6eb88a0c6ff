#!/usr/bin/python3
"""One-screen summary at the end of `make figures`: where the figures are, each run's regime and numbers."""
import argparse
import math
import os

from pipeline.results import Results

ap = argparse.ArgumentParser(description=__doc__)
ap.add_argument("--results", required=True)
ap.add_argument("--manifest", required=True)
ap.add_argument("--figures", required=True)
args = ap.parse_args()
r = Results(args.results, args.manifest)


def num(x, fmt=".3g"):
    return "–" if x is None or not math.isfinite(x) else format(x, fmt)


print(f"\nfigures: {os.path.abspath(args.figures)}/  ({len([f for f in os.listdir(args.figures) if f.endswith('.png')])} PNG + PDF)")
print(f"tables:  {os.path.abspath(args.results)}/")
print(f"\n{'run':12} {'group':11} {'θ':>5} {'regime':24} {'steady':6} {'KE mgD':>8} {'H_p D':>6} {'μ̂_W':>6} {'<I>':>6} {'V_s':>6} {'rolls √gD':>14} {'layers':>6}")
for name, group, angle, s in r.runs:
    if s is None:
        print(f"{name:12} {group:11} {angle:5g} (not analysed)")
        continue
    v = lambda q: s[q][0] if q in s else None
    print(f"{name:12} {group:11} {angle:5g} {s['regime'][2]:24} {'yes' if v('steady') else 'no':6} {num(v('kinetic_energy')):>8} "
          f"{num(v('hydrostatic_height')):>6} {num(v('wall_friction')):>6} {num(v('mean_inertial_number')):>6} {num(v('sliding_velocity')):>6} "
          f"{num(v('roll_amplitude')) + ' ± ' + num(s['roll_amplitude'][1] if 'roll_amplitude' in s else None):>14} {num(v('layering')):>6}")
f = r.fits("main")
for branch in ("unidirectional", "convective"):
    if f.get(f"{branch}.mu_s") and math.isfinite(f[f"{branch}.mu_s"][0]):
        print(f"μ(I) {branch}: μ_s = {num(f[branch + '.mu_s'][0])}, μ₂ = {num(f[branch + '.mu_2'][0])}, I₀ = {num(f[branch + '.I_0'][0])}")
    elif f.get(f"{branch}.mu_s"):
        print(f"μ(I) {branch}: not fitted ({f[branch + '.mu_s'][2]})")
print("compare with the paper: make check-published PRESET=...\n")
