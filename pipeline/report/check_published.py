#!/usr/bin/python3
"""Compare every claim of the paper (data/published.toml) with our committed results; print one table.

Each row: quantity, paper, ours (± error), tolerance, and pass / FAIL / missing (no run of the preset
measures it yet) / untested (the preset has no run for it: the row names the run it would need). A row
measured on a window its run flagged as not steady says so: `pass (not steady)`, `FAIL (not steady)`.
The definitions and tolerances, with the paper's sentences: docs/check.md. Exits 1 when a row fails.
"""
import argparse
import math
import os
import sys
import tomllib

import numpy as np

from pipeline import ROOT
from pipeline.provenance import committed
from pipeline.report import claims as c
from pipeline.report.onset import onset
from pipeline.report.sensitivity_verdicts import Verdicts
from pipeline.results import Results


class Table:
    """The rows, in the order they are added."""

    def __init__(self):
        self.rows = []

    def add(self, quantity, paper, ours, tolerance, ok, steady=True, status=None):
        """ok: True pass, False FAIL, None missing; steady False marks the status (not steady)."""
        status = status or ("missing" if ok is None else ("pass" if ok else "FAIL"))
        if status in ("pass", "FAIL") and not steady:
            status += " (not steady)"
        self.rows.append((quantity, fmt(paper), fmt(ours), tolerance, status))

    def count(self, word):
        return sum(1 for r in self.rows if r[4].split()[0] == word)


def fmt(x, e=None):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if isinstance(x, str):
        return x
    if isinstance(x, tuple):
        return fmt(*x)
    s = f"{x:.4g}"
    return s + (f" ± {e:.2g}" if e is not None and math.isfinite(e) and e > 0 else "")


def flowing(s):
    return s["regime"][2] != "stopped"


def measured(fn, *args):
    """fn(*args), or None when the tables cannot give it (a tiny or stopped run): the row is then missing."""
    try:
        x = fn(*args)
    except (OSError, ValueError, IndexError, KeyError, ZeroDivisionError, np.linalg.LinAlgError, FloatingPointError):
        return None
    if isinstance(x, tuple):
        return None if any(v is None or not math.isfinite(v) for v in x) else x
    return None if x is None or not math.isfinite(x) else x


def each(table, quantity, paper, tolerance, runs, measure, passes, shown):
    """One row for a claim about several flows: ours lists every flowing run's value (a pile at rest is no
    flow the claim is about); it passes when every run does, and is missing when no run can be measured.
    `measure(name, angle, summary)` → value or None."""
    values = [(a, s, measured(measure, n, a, s)) for n, _, a, s in runs if flowing(s)]
    values = [(a, s, v) for a, s, v in values if v is not None]
    if not values:
        table.add(quantity, paper, None, tolerance, None)
        return
    failing = [a for a, _, v in values if not passes(v)]
    ours = "; ".join(f"{a:g}°: {shown(v)}" for a, _, v in values)
    if failing:
        ours += f" (fails at {', '.join(f'{a:g}°' for a in failing)})"
    table.add(quantity, paper, ours, tolerance, not failing, steady=all(c.steady(s) for _, s, _ in values))


def at_angles(runs, angles):
    return [r for r in runs if round(r[2]) in angles]


def branches_compared(table, quantity, pub, main, measure, figure):
    """A row: the mean of `measure(name, angle, summary)` over the paper's unidirectional angles above
    its mean over the convective ones (flowing runs only)."""
    means = {}
    for label in ("unidirectional", "convective"):
        values = [measured(measure, n, a, s) for n, _, a, s in at_angles(main, pub["regimes"][label]) if flowing(s)]
        values = [v for v in values if v is not None]
        means[label] = np.mean(values) if values else None
    ok = None if None in means.values() else means["unidirectional"] > means["convective"]
    table.add(quantity, "unidirectional > convective",
              None if ok is None else f"{means['unidirectional']:.3f} against {means['convective']:.3f}", figure, ok)


# ---- the side-wall sweep: flow, structure, walls ----

def theta_min_row(table, quantity, runs, paper, low, high, tolerance):
    """θ_min of a sweep, or the bound it gives (pipeline/report/onset.py): a bound outside the paper's range
    FAILs; one that overlaps it is not testable by the preset, and the row names the run that would be."""
    o = onset([(a, flowing(s)) for _, _, a, s in runs])
    ok = None if o is None else o.verdict(low, high, tolerance)
    undecided = ok is None and o is not None
    ours = None if o is None else o.text() + (f" (deciding it needs {o.deciding_run()})" if undecided else "")
    table.add(quantity, paper, ours, f"±{tolerance}", ok, status="untested" if undecided else None)


def regime_rows(table, pub, by_angle):
    reg = pub["regimes"]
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
            table.add(f"regime at {a}°", label, ours, "label (±1° for oscillating)", ok,
                      steady=s is None or not flowing(s) or c.steady(s))


def wall_friction_rows(table, pub, main, by_angle):
    w = pub["wall_friction"]
    for a_text, value in w["values"].items():
        s = by_angle.get(int(a_text))
        ours, err = (None, None) if s is None else s["wall_friction"][:2]
        tol = w["rounding"] + w["sigmas"] * (err or 0)
        table.add(f"μ̂_W at {a_text}°", value, (ours, err), f"±{tol:.3g} ({w['figure']}: ±{w['rounding']} + 2σ)",
                  None if ours is None else abs(ours - value) <= tol, steady=s is None or c.steady(s))
    flows = [(a, s) for _, _, a, s in main if flowing(s)]
    steps = [(a, s["wall_friction"][0] - p["wall_friction"][0], math.hypot(s["wall_friction"][1], p["wall_friction"][1]))
             for (_, p), (a, s) in zip(flows, flows[1:])]
    worst = min(steps, key=lambda x: x[1] / max(x[2], 1e-12)) if steps else None
    k = pub["wall_friction_increasing"]
    table.add("μ̂_W never decreases with θ", "non-decreasing (Table II)",
              None if worst is None else f"least step {worst[1]:+.4f} ± {worst[2]:.2g} (to {worst[0]:g}°)",
              f"no step below −{k['sigmas']:g}σ", None if worst is None else worst[1] >= -k["sigmas"] * worst[2],
              steady=all(c.steady(s) for _, s in flows))
    r = pub["wall_friction_ratio"]
    s = by_angle.get(r["angle"])
    ours = None if s is None else s["wall_friction_ratio"][:2]
    table.add(f"μ̂_W H_p/W at {r['angle']}°", r["value"], ours, f"±{r['rounding'] + 2 * ours[1]:.3g} (±{r['rounding']} + 2σ)"
              if ours else f"±{r['rounding']}", None if ours is None else abs(ours[0] - r["value"]) <= r["rounding"] + 2 * ours[1],
              steady=s is None or c.steady(s))
    ratios = [(a, s["wall_friction_ratio"][0]) for a, s in flows if math.isfinite(s["wall_friction_ratio"][0])]
    top = max(ratios, key=lambda x: x[1]) if ratios else None
    table.add("μ̂_W H_p/W largest at the largest angle", f"at {r['angle']}°",
              None if top is None else f"largest {top[1]:.4g} at {top[0]:g}°", "the angle", None if top is None else
              round(top[0]) == r["angle"])


def nu_row(table, pub, main):
    n = pub["nu_unidirectional"]
    runs = [s for _, _, a, s in at_angles(main, n["angles"]) if flowing(s)]
    if not runs:
        table.add("ν̄, unidirectional bulk (14–17°)", n["value"], None, f"±{n['tolerance']}", None)
        return
    nu = sum(s["bulk_packing_fraction"][0] for s in runs) / len(runs)
    table.add("ν̄, unidirectional bulk (14–17°)", n["value"], nu, f"±{n['tolerance']} ({n['figure']})",
              abs(nu - n["value"]) <= n["tolerance"], steady=all(c.steady(s) for s in runs))


def energy_rows(table, pub, by_angle, main, res, steady_interval):
    k = pub["kinetic_energy_high_angles"]
    for a in k["angles"]:
        s = by_angle.get(a)
        ours = None if s is None else s["kinetic_energy"][:2]
        table.add(f"kinetic energy at {a}° (mgD)", k["value"], ours, f"×/÷ {k['factor']} ({k['figure']})",
                  None if s is None else 1 / k["factor"] <= ours[0] / k["value"] <= k["factor"], steady=s is None or c.steady(s))
    d = pub["steady_distance"]
    distance = lambda n, a, s: c.steady_distance(res.table(n, "energy"), s, steady_interval)
    shown = lambda v: f"{v[0]:.0f} D" if v[1] else f"not steady by {v[0]:.0f} D"
    each(table, f"steady within 3 m = {d['distance']:g} D of travel ({min(d['steady_angles'])}–{max(d['steady_angles'])}°)",
         f"≤ {d['distance']:g} D", d["figure"], [r for r in at_angles(main, d["steady_angles"]) if flowing(r[3])],
         lambda n, a, s: (lambda v: (v[0], float(v[1])))(distance(n, a, s)), lambda v: v[1] == 1 and v[0] <= d["distance"],
         shown)
    each(table, f"not yet steady after 3 m ({min(d['accelerated_angles'])}–{max(d['accelerated_angles'])}°)",
         f"> {d['distance']:g} D", d["figure"], at_angles(main, d["accelerated_angles"]),
         lambda n, a, s: (lambda v: (v[0], float(v[1])))(distance(n, a, s)), lambda v: v[1] == 0 or v[0] > d["distance"],
         shown)


def structure_rows(table, pub, main, res, width):
    f = pub["free_surface"]
    bulge = lambda n, a, s: c.surface_bulge(res.table(n, "map_yz"), width)
    each(table, "free surface convex (14–17°)", "higher in the centre", f"≥ {f['minimum']} D ({f['figure']})",
         at_angles(main, f["convex_angles"]), bulge, lambda v: v >= f["minimum"], lambda v: f"{v:+.2f} D")
    each(table, "free surface concave (19–23°)", "lower in the centre", f"≤ −{f['minimum']} D ({f['figure']})",
         at_angles(main, f["concave_angles"]), bulge, lambda v: v <= -f["minimum"], lambda v: f"{v:+.2f} D")
    h = pub["flow_height_convective"]
    each(table, "flow height H_v, convective (19–23°)", f"≈ {h['value']:g} D", f"×/÷ {h['factor']}",
         at_angles(main, pub["regimes"]["convective"]), lambda n, a, s: s["velocity_max_height"][0],
         lambda v: 1 / h["factor"] <= v / h["value"] <= h["factor"], lambda v: f"{v:.3g} D")
    i = pub["inverted_density"]
    each(table, "inverted density profile, ν_max > 0.4 (19–23°)", f"ν_max > {i['nu_max']}, above z0",
         f"ν_max > {i['nu_max']}, ≥ {i['height']:g} D above z0 ({i['figure']})", at_angles(main, i["angles"]),
         lambda n, a, s: c.inverted_density(res.table(n, "profile_z"), s),
         lambda v: v[0] > i["nu_max"] and v[1] >= i["height"], lambda v: f"ν_max {v[0]:.3f} at z0 + {v[1]:.2f} D")
    r = pub["convective_density_range"]
    each(table, "ν̄ in the dense and dilute regimes' common range (19–23°)", f"{r['low']}–{r['high']}", "the range",
         at_angles(main, r["angles"]), lambda n, a, s: s["bulk_packing_fraction"][0],
         lambda v: r["low"] <= v <= r["high"], lambda v: f"{v:.3f}")
    wl = pub["wall_layers"]
    each(table, "a layer of grains along each side wall", "2 walls", f"peak − dip ≥ {wl['prominence']} ({wl['figure']})",
         [r for r in main if flowing(r[3])], lambda n, a, s: c.wall_layers(res.table(n, "map_yz"), s, width, wl["prominence"]),
         lambda v: v == 2, lambda v: f"{v:g}")
    layered = [s["layering"][0] for _, _, a, s in at_angles(main, pub["regimes"]["unidirectional"])]
    convective = [s["layering"][0] for _, _, a, s in at_angles(main, pub["regimes"]["convective"])]
    ok = None if not layered or not convective else max(convective) < min(layered)
    table.add("layering gone with the rolls", "layered ≫ convective",
              None if ok is None else f"least layered {min(layered):.3g}, most convective {max(convective):.3g}",
              f"least layered above every convective ({pub['layering']['figure']})", ok)
    d = pub["dilation"]
    flows = [(a, s) for _, _, a, s in main if flowing(s)]
    for quantity, key, sign in (("H_p grows with θ", "hydrostatic_height", 1), ("ν̄ falls with θ", "bulk_packing_fraction", -1)):
        rho = measured(c.rank_correlation, np.array([a for a, _ in flows]), np.array([s[key][0] for _, s in flows]))
        table.add(quantity, f"Spearman ρ {'≥' if sign > 0 else '≤'} {sign * d['rank']:g}", rho, d["figure"],
                  None if rho is None else sign * rho >= d["rank"], steady=all(c.steady(s) for _, s in flows))
    hv = pub["velocity_max_height"]
    each(table, "v_x peaks above H_p (H_v − H_p)", "> 0", f"> 0 ({hv['figure']})", [r for r in main if flowing(r[3])],
         lambda n, a, s: s["velocity_max_height"][0] - s["hydrostatic_height"][0], lambda v: v > 0, lambda v: f"{v:+.2f} D")


def wall_rows(table, pub, main, res, width):
    flows = [r for r in main if flowing(r[3])]
    w = pub["wall_friction_depth"]
    each(table, "μ_W(z) weakens with depth (upper − lower half)", "> 0", f"> 0 ({w['figure']})", flows,
         lambda n, a, s: c.wall_friction_rise(res.table(n, "wall_z"), s), lambda v: v > 0, lambda v: f"{v:+.3f}")
    ws = pub["wall_share"]
    each(table, "walls' share of the vertical force balance", "≈ 1 %", f"{100 * ws['low']:.2g}–{100 * ws['high']:.2g} %",
         flows, lambda n, a, s: c.wall_support_share(res.table(n, "profile_z"), a),
         lambda v: ws["low"] <= v <= ws["high"], lambda v: f"{100 * v:.2f} %")
    hy = pub["hydrostatic"]
    each(table, "P(z) linear over the bulk (R²)", f"≥ {hy['r2']}", hy["figure"], flows,
         lambda n, a, s: c.hydrostatic_linearity(res.table(n, "profile_z")), lambda v: v >= hy["r2"], lambda v: f"{v:.4f}")
    bp = pub["base_pressure"]
    each(table, "P_B(y) largest at the centre (centre − sides)", "> 0", f"> 0 ({bp['figure']})", flows,
         lambda n, a, s: (lambda p: c.centre_minus_sides(p["base_y"], p["base_pressure"], width))(res.table(n, "profile_y")),
         lambda v: v > 0, lambda v: f"{v:+.3f}")
    branches_compared(table, "P_B(y) fluctuates more in unidirectional flows (relative RMS)", pub, main,
                      lambda n, a, s: c.base_pressure_spread(res.table(n, "profile_y"), width), bp["figure"])
    sl = pub["shear_layer"]
    shear = lambda n, a, s: c.shear_layer_width(res.table(n, "profile_y"), width, sl["level"])
    each(table, "walls' shear layer, unidirectional (14–17°, fraction of W)", "≈ 1/3",
         f"{sl['unidirectional'] - sl['tolerance']:.3f}–{sl['unidirectional'] + sl['tolerance']:.3f} ({sl['figure']})",
         at_angles(main, pub["regimes"]["unidirectional"]), shear,
         lambda v: abs(v - sl["unidirectional"]) <= sl["tolerance"], lambda v: f"{v:.3f}")
    each(table, "sheared through the whole width, convective (19–23°)", f"≥ {sl['convective_minimum']:.3f} W",
         f"≥ {sl['convective_minimum']:.3f} ({sl['figure']})", at_angles(main, pub["regimes"]["convective"]), shear,
         lambda v: v >= sl["convective_minimum"], lambda v: f"{v:.3f}")


def temperature_rows(table, pub, main, res, width):
    t = pub["temperature"]
    each(table, "T(z) nearly constant over the bulk, unidirectional (relative RMS)", f"≤ {t['bulk_spread']}", t["figure"],
         at_angles(main, pub["regimes"]["unidirectional"]),
         lambda n, a, s: c.bulk_temperature_spread(res.table(n, "profile_z"), s), lambda v: v <= t["bulk_spread"],
         lambda v: f"{v:.3f}")
    flows = [r for r in main if flowing(r[3])]
    each(table, "basal layer hotter than the bulk (T_basal / T̄_bulk)", "> 1", t["figure"], flows,
         lambda n, a, s: c.basal_over_bulk_temperature(res.table(n, "profile_z"), s), lambda v: v > 1, lambda v: f"{v:.2f}")
    each(table, "hottest base near the centre (|y − W/2|/W)", f"≤ {t['centre']:.3f}", t["figure"], flows,
         lambda n, a, s: c.hottest_base_position(res.table(n, "profile_y"), width), lambda v: v <= t["centre"],
         lambda v: f"{v:.3f}")
    ip = pub["inertial_number_profile"]
    spread = lambda n, a, s: c.inertial_number_spread(res.table(n, "profile_z"))
    each(table, "I(z) ≈ ⟨I⟩, convective (relative RMS over 1.5–6.5 D)", f"≤ {ip['spread']}", ip["figure"],
         at_angles(main, pub["regimes"]["convective"]), spread, lambda v: v <= ip["spread"], lambda v: f"{v:.3f}")
    branches_compared(table, "I(z) oscillates more in unidirectional flows (relative RMS)", pub, main, spread, ip["figure"])
    dw = pub["downwelling"]
    corr = lambda n, a, s: c.downwelling_correlations(res.table(n, "map_yz"), s, width)
    each(table, "down-welling faster: corr(v_z, v_x), convective", "< 0", dw["figure"],
         at_angles(main, pub["regimes"]["convective"]), lambda n, a, s: corr(n, a, s)[0], lambda v: v < 0, lambda v: f"{v:+.2f}")
    each(table, "down-welling denser: corr(v_z, ν), convective", "< 0", dw["figure"],
         at_angles(main, pub["regimes"]["convective"]), lambda n, a, s: corr(n, a, s)[1], lambda v: v < 0, lambda v: f"{v:+.2f}")


# ---- rheology: Bagnold, μ(I), ν̄(I) ----

def bagnold_rows(table, pub, res, by_angle):
    b, vs = pub["bagnold_ratio"], pub["sliding_velocity_fit"]
    bag = res.fit_table("main", "bagnold")
    if bag is None:
        table.add("worst |A/A_pred − 1|", f"≤ {b['tolerance']}", None, "upper bound", None)
        return
    for k, a in enumerate(bag["angle_deg"]):
        s = by_angle.get(round(a))
        steady = s is None or c.steady(s)
        ratio, err = bag["A_ratio"][k], bag["A_ratio_error"][k]
        table.add(f"A/A_pred at {a:g}°", 1.0, (ratio, err), f"±{b['tolerance']} ({b['figure']})",
                  abs(ratio - 1) <= b["tolerance"], steady=steady)
        fit, meas = bag["sliding_velocity_fit"][k], bag["sliding_velocity_measured"][k]
        table.add(f"V_s fitted against measured at {a:g}°", "excellent fit", f"{fit:.4g} against {meas:.4g}",
                  f"±{int(100 * vs['tolerance'])} % ({vs['figure']})", abs(fit / meas - 1) <= vs["tolerance"], steady=steady)
    worst = max(abs(x - 1) for x in bag["A_ratio"])
    table.add("worst |A/A_pred − 1|", f"≤ {b['tolerance']}", worst, "upper bound", worst <= b["tolerance"],
              steady=all(c.steady(by_angle[round(a)]) for a in bag["angle_deg"] if round(a) in by_angle))
    lin = pub["sliding_velocity_linear"]
    r2 = measured(c.r_squared, np.tan(np.radians(bag["angle_deg"])), bag["sliding_velocity_measured"])
    table.add("V_s linear in tan θ (R²)", f"≥ {lin['r2']}", r2, lin["figure"], None if r2 is None else r2 >= lin["r2"])


def branch_points(pub, points):
    """(branch name, the points' indices) by the paper's assignment of its angles."""
    m = pub["mu_i"]
    angles = np.round(points["angle_deg"])
    return [(name, [k for k, a in enumerate(angles) if a in m[f"{name}_angles"] and points["branch"][k] >= 0])
            for name in ("unidirectional", "convective")]


def chi2_of(fits, branch):
    """(χ², degrees of freedom) of a branch's μ(I) fit (flatchute-fit notes "N degrees of freedom"); (NaN, 0)
    when it has none."""
    value, _, note = fits.get(f"{branch}.mu_i_chi2", (math.nan, 0, ""))
    words = note.split()
    return value, int(words[0]) if words and words[0].isdigit() else 0


def mu_i_rows(table, pub, res, by_angle):
    m, points, fits = pub["mu_i"], res.fit_table("main", "mu_i_points"), res.fits("main")
    if points is None:
        table.add("μ(I) convective I_0", m["convective"]["I_0"], None, "", None)
        return
    for name, ks in branch_points(pub, points):
        law = m[name]
        residual = [abs(points["effective_friction"][k] - c.mu_of_i(points["inertial_number"][k], law["mu_s"], law["mu_2"],
                                                                      law["I_0"])) for k in ks]
        worst = max(range(len(ks)), key=lambda j: residual[j]) if ks else None
        table.add(f"μ(I) {name}: largest |μ − μ_paper(⟨I⟩)| over our points", f"≤ {m['tolerance_mu']}",
                  None if worst is None else f"{residual[worst]:.4f} (at {points['angle_deg'][ks[worst]]:g}°)",
                  f"{m['tolerance_mu']} ({m['figure']})", None if worst is None else residual[worst] <= m["tolerance_mu"],
                  steady=all(c.steady(by_angle[round(points["angle_deg"][k])]) for k in ks))
        chi2, dof = chi2_of(fits, name)
        p = measured(c.chi2_survival, chi2, dof)
        table.add(f"μ(I) {name}: the law describes our points (χ² p-value)", f"≥ {m['chi2_p']}",
                  None if p is None else f"{p:.3g} (χ² {chi2:.4g}, {dof} dof)", "p ≥ 0.001", None if p is None else p >= m["chi2_p"])
    convective_parameter_rows(table, m, fits)
    inverse_rows(table, pub, points, by_angle)


def convective_parameter_rows(table, m, fits):
    """μ_s, μ_2, I_0 of the convective branch, where our I range brackets I_0; errors scaled by sqrt(χ²/dof)."""
    chi2, dof = chi2_of(fits, "convective")
    scale = math.sqrt(max(chi2 / dof, 1.0)) if dof > 0 and math.isfinite(chi2) else math.nan
    values = {q: fits.get(f"convective.{q}", (math.nan, math.nan))[:2] for q in ("mu_s", "mu_2", "I_0")}
    physical = 0 <= values["mu_s"][0] < values["mu_2"][0] and values["I_0"][0] > 0
    described = dof > 0 and c.chi2_survival(chi2, dof) >= m["chi2_p"]
    fitted = all(math.isfinite(v[0]) for v in values.values())
    caveat = "" if physical or not fitted else "; not a physical set"
    caveat += "" if described or not fitted else "; the law does not describe the points (χ² row)"
    for q in ("mu_s", "mu_2", "I_0"):
        ours, err = values[q][0], values[q][1] * scale
        tol = m["sigmas"] * err + m["convective"]["rounding"][q]
        ok = None if not math.isfinite(ours) else physical and described and abs(ours - m["convective"][q]) <= tol
        table.add(f"μ(I) convective {q}", m["convective"][q], (ours, err), f"±{tol:.2g} (2σ scaled + rounding){caveat}", ok)


def inverse_rows(table, pub, points, by_angle):
    """Our ⟨I⟩ against the paper's law of the angle's branch at the paper's μ (Table II's μ̂_W, our H_p)."""
    m, inv, w = pub["mu_i"], pub["mu_i_inverse"], pub["wall_friction"]["values"]
    for name, ks in branch_points(pub, points):
        law = m[name]
        for k in ks:
            a = round(points["angle_deg"][k])
            s = by_angle.get(a)
            if s is None or str(a) not in w:
                continue
            width = s["width"][0]
            mu_at = lambda mu_w: math.tan(math.radians(a)) - mu_w * (s["hydrostatic_height"][0] - c.Z0) / width
            ends = [c.i_of_mu(mu_at(w[str(a)] + d), law["mu_s"], law["mu_2"], law["I_0"]) for d in (inv["rounding"], -inv["rounding"])]
            i, ie = points["inertial_number"][k], points["inertial_number_error"][k]
            ok = all(math.isfinite(e) for e in ends) and min(ends) - inv["sigmas"] * ie <= i <= max(ends) + inv["sigmas"] * ie
            paper = f"{min(ends):.3g}–{max(ends):.3g}" if all(math.isfinite(e) for e in ends) else "outside the law"
            table.add(f"⟨I⟩ at {a}° from the paper's {name} law at its μ", paper, (i, ie), f"the interval ± 2σ ({inv['figure']})",
                      ok, steady=c.steady(s))
    q = pub["mu_i_18"]
    s = by_angle.get(q["angle"])  # the run's own ⟨I⟩ and μ (the fit's point of that angle): a stand-in's when substituted
    if s is not None:
        i, mu = s["mean_inertial_number"][0], s["effective_friction"][0]
        near = {n: c.i_of_mu(mu, m[n]["mu_s"], m[n]["mu_2"], m[n]["I_0"]) for n in ("convective", "unidirectional")}
        gap = {n: abs(i - v) if math.isfinite(v) else math.inf for n, v in near.items()}
        table.add(f"⟨I⟩ at {q['angle']}° on the convective law", "nearer the convective law",
                  f"⟨I⟩ {i:.3f}; the laws at our μ {mu:.3f}: convective {near['convective']:.3f}, unidirectional "
                  f"{near['unidirectional']:.3f}", "the nearer law", gap["convective"] < gap["unidirectional"],
                  steady=c.steady(by_angle[q["angle"]]))


def transition_rows(table, pub, res, by_angle):
    points, fits = res.fit_table("main", "mu_i_points"), res.fits("main")
    if points is None:
        return
    below = [k for k, a in enumerate(points["angle_deg"]) if round(a) == max(pub["mu_i"]["unidirectional_angles"])]
    above = [k for k, a in enumerate(points["angle_deg"]) if round(a) == min(pub["mu_i"]["convective_angles"])]
    d = pub["inertial_number_drop"]
    if below and above:
        ratio = points["inertial_number"][above[0]] / points["inertial_number"][below[0]]
        table.add(f"⟨I⟩ drops at the transition ({points['angle_deg'][below[0]]:g}° → {points['angle_deg'][above[0]]:g}°)",
                  f"ratio ≤ {d['ratio']}", ratio, "\"drastic\": a quarter or more", ratio <= d["ratio"])
        j = pub["nu_jump"]
        jump = points["packing_fraction"][above[0]] - points["packing_fraction"][below[0]]
        err = math.hypot(points["packing_fraction_error"][above[0]], points["packing_fraction_error"][below[0]])
        table.add("ν̄ breaks at the transition", "lower above", (jump, err), f"< −{j['sigmas']:g}σ", jump < -j["sigmas"] * err)
    nl = pub["nu_of_i"]
    for name, ks in branch_points(pub, points):
        slope = fits.get(f"{name}.nu_slope", (math.nan,))[0]
        r2 = measured(c.r_squared, points["inertial_number"][ks], points["packing_fraction"][ks]) if len(ks) > 2 else None
        table.add(f"ν̄(⟨I⟩) {name}: decreasing, linear", f"slope < 0, R² ≥ {nl['r2']}",
                  None if r2 is None else f"slope {slope:.3g}, R² {r2:.3f}", nl["figure"],
                  None if r2 is None or not math.isfinite(slope) else slope < 0 and r2 >= nl["r2"])
    dev = pub["deviator"]["maximum"]
    devs = [s["deviator_relative_difference"][0] for s in by_angle.values() if flowing(s)]
    table.add("max |γ̇| vs deviator (tests ∂_z of the width-averaged v_z)", f"< {dev}", max(devs) if devs else None,
              "upper bound", None if not devs else max(devs) < dev)


# ---- the variant runs ----

CLAIM_TESTS = {
    "unidirectional": ("unidirectional-layered", lambda s, cl: s["regime"][2] == "unidirectional-layered",
                       lambda s: s["regime"][2]),
    "not_unidirectional": ("flowing, not unidirectional", lambda s, cl: flowing(s) and not s["regime"][2].startswith("unidirectional"),
                           lambda s: s["regime"][2]),
    "rolls": ("a roll pair turning the paper's way", lambda s, cl: s["rolls_present"][0] == 1 and s["roll_amplitude"][0] > 0,
              lambda s: f"rolls {s['roll_amplitude'][0]:+.3g} ({'present' if s['rolls_present'][0] == 1 else 'not present'}; "
                        f"> 0: down in the centre)"),
    "no_rolls": ("flowing, no roll pair", lambda s, cl: flowing(s) and s["rolls_present"][0] == 0,
                 lambda s: f"{s['regime'][2]}, rolls {s['roll_amplitude'][0]:+.3g}"),
    "stopped": ("at rest", lambda s, cl: not flowing(s), lambda s: f"{s['regime'][2]}, {s['kinetic_energy'][0]:.3g} mgD"),
    "dilute": ("dilute", lambda s, cl: s["bulk_packing_fraction"][0] < cl["dilute_below"],
               lambda s: f"ν̄ {s['bulk_packing_fraction'][0]:.3g}"),
}


def variant_rows(table, pub, res):
    bp = pub["bumpy"]
    bumpy = res.group("bumpy")
    theta_min_row(table, "θ_min, bumpy base (°)", bumpy, bp["theta_min"], bp["theta_min"], bp["theta_min"], bp["tolerance"])
    fl = [s for _, _, _, s in bumpy if flowing(s)]
    ke = sum(s["kinetic_energy"][0] for s in fl) / len(fl) if fl else None
    table.add("kinetic energy, bumpy base (mgD)", bp["kinetic_energy"], ke, f"×/÷ {bp['factor']}",
              None if ke is None else 1 / bp["factor"] <= ke / bp["kinetic_energy"] <= bp["factor"],
              steady=all(c.steady(s) for s in fl))
    py = pub["periodic_y"]
    o = onset([(a, flowing(s)) for _, _, a, s in res.group("periodic_y")])
    ours = ("" if o is None else f"our W = 68 D periodic runs: θ_min {o.text()}; ") + py["untested"]
    table.add("θ_min, periodic y (°): the paper's small periodic cell", f"{py['theta_min_low']:g}–{py['theta_min_high']:g}",
              ours, "", None, status="untested")
    for name, claim in pub["claims"].items():
        runs = {round(a): s for _, _, a, s in res.group(claim["group"])}
        for test, (expected, passes, shown) in CLAIM_TESTS.items():
            for a in claim.get(test, []):
                s = runs.get(a)
                tolerance = f"ν̄ < {claim['dilute_below']}" if test == "dilute" else "label" + (" and sense" if test == "rolls" else "")
                table.add(f"{claim['group']} at {a}°: {expected}", expected, None if s is None else shown(s), tolerance,
                          None if s is None else passes(s, claim), steady=s is None or not flowing(s) or c.steady(s))
        if "untested" in claim:
            table.add(f"{claim['group']}: not tested by the preset", "", claim["untested"], "", None, status="untested")
    for key, (sentence, run) in pub["untested"].items():
        table.add(f"{key.replace('_', ' ')}: not tested by the preset", sentence, f"needs {run}", "", None, status="untested")


def check(pub, res):
    table = Table()
    main = res.group("main")
    by_angle = {round(a): s for _, _, a, s in main}
    width = main[0][3]["width"][0] if main else 68.0
    steady_interval = steady_interval_of(res, main)
    t = pub["theta_min"]
    theta_min_row(table, "θ_min, side walls (°)", main, t["value"], t["value"], t["value"], t["tolerance"])
    regime_rows(table, pub, by_angle)
    nu_row(table, pub, main)
    wall_friction_rows(table, pub, main, by_angle)
    energy_rows(table, pub, by_angle, main, res, steady_interval)
    structure_rows(table, pub, main, res, width)
    wall_rows(table, pub, main, res, width)
    temperature_rows(table, pub, main, res, width)
    bagnold_rows(table, pub, res, by_angle)
    mu_i_rows(table, pub, res, by_angle)
    transition_rows(table, pub, res, by_angle)
    variant_rows(table, pub, res)
    return table


def steady_interval_of(res, main):
    """averaging.steady_interval of the sweep's runs (their config.toml), 200 when none says."""
    for name, _, _, _ in main:
        path = os.path.join(res.dir, name, "config.toml")
        if os.path.exists(path):
            with open(path, "rb") as f:
                return tomllib.load(f).get("averaging", {}).get("steady_interval", 200.0)
    return 200.0


def repository_path(path):
    """PATH as seen from the repository's root when it lies inside it: the committed table must not
    depend on where the checkout is (make campaign-commit passes absolute paths)."""
    relative = os.path.relpath(os.path.abspath(path), ROOT)
    return path if relative.startswith("..") else relative


def counts_line(table):
    steady = lambda word: sum(1 for r in table.rows if r[4] == f"{word} (not steady)")
    return (f"{table.count('pass')} pass ({steady('pass')} of them not steady), {table.count('FAIL')} FAIL "
            f"({steady('FAIL')} not steady), {table.count('missing')} missing (no run of the preset has measured it yet), "
            f"{table.count('untested')} not testable by the preset")


def write_markdown(path, table, results, explanations, edited=(), verdicts=None):
    """The table for people checking the numbers: each FAIL with the measured sentences that explain it,
    and with `verdicts` (sensitivity_verdicts.Verdicts) what the sensitivity campaign measured on each row."""
    why = {}
    if explanations:
        with open(explanations, "rb") as f:
            why = tomllib.load(f).get("fail", {})
    unexplained = [r[0] for r in table.rows if r[4].startswith("FAIL") and r[0] not in why]
    with open(path + ".tmp", "w") as f:
        f.write(f"# The paper's numbers against ours ({repository_path(results)})\n\n")
        f.write("Written by `make check-published` (`pipeline/report/check_published.py`; the paper's claims, their sentences and "
                "the tolerances with their reasons in `data/published.toml`; the definitions in `docs/check.md`). Units: "
                "degrees, mgD, D, sqrt(gD); the errors are the spread of the averaging window's blocks (standard error). "
                "`(not steady)`: measured on a window its run flagged as not steady.\n\n")
        if edited:
            f.write(f"**Made from {len(edited)} edited committed file(s), whose hashes their logs do not give "
                    f"(`--accept-edited`): {', '.join(repository_path(p) for p in edited)}.**\n\n")
        f.write(f"**{counts_line(table)}.**\n\n")
        if verdicts:
            f.write(f"The last column: what the sensitivity campaign ({repository_path(verdicts.sens.dir)}: "
                    f"{sum(1 for r in verdicts.sens.runs if r[3] is not None)} of {len(verdicts.sens.runs)} runs "
                    "committed) measured on the row, each stand-in checked by this table's own definition in place "
                    "of the paper campaign's run (a row over several angles with all of a group's runs in place), "
                    "and its verdict: **branch** (a realisation reaches the paper's value: "
                    "k of n), **moved** (a named setup variant does), **robust** (neither), **holds** / **varies** "
                    "(the row passes; every stand-in too / not), pending; on a claim the paper preset cannot test, "
                    "**holds** / **fails** (every run that tests it is / some run is not in a state a realisation "
                    "of the drop reaches at its angle) (`pipeline/report/sensitivity_verdicts.py`, "
                    "`docs/sensitivity.md`).\n\n")
        f.write("| quantity | paper | ours (± error) | tolerance | status | why (measured) |"
                + (" sensitivity (measured) |\n|---|---|---|---|---|---|---|\n" if verdicts else "\n|---|---|---|---|---|---|\n"))
        for quantity, paper, ours, tolerance, status in table.rows:
            note = why.get(quantity, "no explanation yet") if status.startswith("FAIL") else ""
            cells = [quantity, paper, ours, tolerance, f"**{status}**" if status.startswith("FAIL") else status, note]
            if verdicts:
                cells.append(verdicts.verdict(quantity, ours, status))
            f.write("| " + " | ".join(str(x).replace("|", "\\|") for x in cells) + " |\n")
        if unexplained:
            f.write(f"\n{len(unexplained)} FAIL without an explanation yet: {', '.join(unexplained)}.\n")
    os.replace(path + ".tmp", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--results", required=True)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--published", required=True)
    ap.add_argument("--markdown", help="also write the table as Markdown there, each FAIL with its explanation")
    ap.add_argument("--explanations", help="TOML: [fail] \"quantity\" = \"what was measured that explains the FAIL\"")
    ap.add_argument("--sensitivity", nargs=3, metavar=("RESULTS", "MANIFEST", "QUESTIONS"),
                    help="the sensitivity campaign's committed results, its manifest and "
                         "data/sensitivity-questions.toml: the Markdown table gains what it measured on each row")
    ap.add_argument("--accept-edited", action="store_true",
                    help="committed results whose hashes their logs do not give: warn and mark the table, not refuse")
    args = ap.parse_args()
    edited = committed.verify(args.results, args.accept_edited)
    with open(args.published, "rb") as f:
        pub = tomllib.load(f)
    with np.errstate(all="ignore"):
        table = check(pub, Results(args.results, args.manifest))
    header = ("quantity", "paper", "ours (± error)", "tolerance", "status")
    widths = [min(60, max(len(str(r[i])) for r in table.rows + [header])) for i in range(5)]
    print("  ".join(h.ljust(w) for h, w in zip(header, widths)))
    for r in table.rows:
        print("  ".join(str(x).ljust(w) for x, w in zip(r, widths)))
    print(f"\n{counts_line(table)} (results: {args.results})")
    verdicts = None
    if args.markdown and args.sensitivity:
        results, manifest, questions = args.sensitivity
        edited += committed.verify(results, args.accept_edited)
        with np.errstate(all="ignore"):
            verdicts = Verdicts(check, flowing, pub, Results(args.results, args.manifest), Results(results, manifest),
                                questions)
            verdicts.measure()
            verdicts.measure_claims()
    if args.markdown:
        write_markdown(args.markdown, table, args.results, args.explanations, edited, verdicts)
        print(f"written: {args.markdown}")
    sys.exit(1 if table.count("FAIL") else 0)


if __name__ == "__main__":
    main()
