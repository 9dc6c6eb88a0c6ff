#!/usr/bin/python3
"""The referee's check (pipeline/report/claims.py, pipeline/report/check_published.py) on synthetic tables with known
answers: each kind of row passes on what the paper describes and FAILs on its opposite. Run by CTest."""
import math

import numpy as np

import pipeline.report.check_published as cp
import pipeline.report.claims as c

W = 68.0
ys = np.arange(0.125, W, 0.25)
zs = np.arange(0.125, 14, 0.25)
Y, Z = np.meshgrid(ys, zs, indexing="ij")
SUMMARY = {"hydrostatic_height": (8.0, 0.0, ""), "basal_temperature": (2.0, 0.0, ""), "steady": (1, 0, ""),
           "window_started_steady": (1, 0, ""), "window_start": (600.0, 0, "")}


def flat(**columns):
    return {k: np.asarray(v, dtype=float).ravel() for k, v in columns.items()}


def surface_map(bulge):
    """ν = 0.6 below a parabolic surface whose centre lies `bulge` D above its edges, 0 above."""
    surface = 8 + bulge * (1 - ((Y - W / 2) / (W / 2)) ** 2)
    return flat(y=Y, z=Z, packing_fraction=np.where(Z < surface, 0.6, 0.0))


# The free surface: convex (centre higher) is positive, concave negative, a flat one neither.
assert abs(c.surface_bulge(surface_map(1.0), W) - 1.0) < 0.2
assert abs(c.surface_bulge(surface_map(-1.0), W) + 1.0) < 0.2
assert abs(c.surface_bulge(surface_map(0.0), W)) < 0.1

# An inverted density profile: ν peaks 3 D above z0; a decreasing one peaks at the bulk's bottom.
inverted = {"z": zs, "packing_fraction_smoothed": 0.5 - 0.02 * (zs - 4.5) ** 2}
nu_max, height = c.inverted_density(inverted, SUMMARY)
assert abs(nu_max - 0.5) < 0.01 and abs(height - 3.0) < 0.2
assert c.inverted_density({"z": zs, "packing_fraction_smoothed": 0.6 - 0.01 * zs}, SUMMARY)[1] < 0.25

# A layer of grains along each wall: a ν peak at 0.5 D and a dip at 1 D; without it, none.
layered = 0.55 + 0.2 * np.exp(-((np.minimum(Y, W - Y) - 0.5) / 0.2) ** 2) - 0.15 * np.exp(-((np.minimum(Y, W - Y) - 1.1) / 0.2) ** 2)
assert c.wall_layers(flat(y=Y, z=Z, packing_fraction=layered), SUMMARY, W) == 2
assert c.wall_layers(flat(y=Y, z=Z, packing_fraction=np.full_like(Y, 0.55)), SUMMARY, W) == 0
one_wall = np.where(Y < W / 2, layered, 0.55)
assert c.wall_layers(flat(y=Y, z=Z, packing_fraction=one_wall), SUMMARY, W) == 1

# μ_W(z) rising with height (weakening with depth) is positive, falling negative.
assert c.wall_friction_rise({"z": zs, "wall_friction": 0.2 + 0.02 * zs}, SUMMARY) > 0
assert c.wall_friction_rise({"z": zs, "wall_friction": 0.4 - 0.02 * zs}, SUMMARY) < 0

# The walls' share of the weight above z0: a P(z) 1 % short of the weight gives 0.01.
nu = np.where(zs < 8, 0.6, 0.0)
dz = 0.25
volume_above = np.array([nu[zs > z].sum() * dz + 0.6 * dz / 2 * (z < 8) for z in zs])
weight = c.GRAIN_DENSITY * math.cos(math.radians(20)) * volume_above
share = c.wall_support_share({"z": zs, "packing_fraction": nu, "pressure": 0.99 * weight}, 20)
assert abs(share - 0.01) < 1e-9, share
assert abs(c.wall_support_share({"z": zs, "packing_fraction": nu, "pressure": weight}, 20)) < 1e-12

# P_B(y) centre − sides; its spread; the hottest base's position.
assert c.centre_minus_sides(ys, 4 + np.cos(math.pi * (ys - W / 2) / W), W) > 0
assert c.centre_minus_sides(ys, 4 - np.cos(math.pi * (ys - W / 2) / W), W) < 0
assert abs(c.base_pressure_spread({"base_y": ys, "base_pressure": 4 + 0.4 * np.sin(ys)}, W) - 0.4 / 4 / math.sqrt(2)) < 0.005
assert c.hottest_base_position({"y": ys, "temperature_base": -(ys - W / 2) ** 2}, W) < 0.01
assert c.hottest_base_position({"y": ys, "temperature_base": (ys - W / 2) ** 2}, W) > 0.49

# The shear layer: v_x(y) rising linearly over the outer 20 D then flat reaches 95 % at 19 D from a wall.
vx = np.minimum(1.0, np.minimum(ys, W - ys) / 20)
assert abs(c.shear_layer_width({"y": ys, "vx": vx}, W) - 19.0 / W) < 0.005

# Spreads: T(z) flat over the bulk → 0; I(z) with ±20 % oscillations → 0.2/sqrt(2).
assert c.bulk_temperature_spread({"z": zs, "temperature": np.full_like(zs, 0.3)}, SUMMARY) < 1e-12
i_z = 0.3 * (1 + 0.2 * np.sin(2 * math.pi * zs / 2.5))  # whole periods over 1.5–6.5 D
assert abs(c.inertial_number_spread({"z": zs, "inertial_number": i_z}) - 0.2 / math.sqrt(2)) < 0.02
assert abs(c.basal_over_bulk_temperature({"z": zs, "temperature": np.full_like(zs, 1.0)}, SUMMARY) - 2.0) < 1e-12

# Rolls turning the paper's way: down in the centre, where v_x and ν are larger → both correlations < 0.
roll = np.sin(math.pi * Z / 8) * np.cos(2 * math.pi * Y / W)  # > 0 at the walls (up), < 0 in the centre (down)
rolls = flat(y=Y, z=Z, vz=0.05 * roll, vx=8 - roll, packing_fraction=0.45 - 0.05 * roll)
cx, cn = c.downwelling_correlations(rolls, SUMMARY, W)
assert cx < -0.9 and cn < -0.9
reversed_rolls = flat(y=Y, z=Z, vz=-0.05 * roll, vx=8 - roll, packing_fraction=0.45 - 0.05 * roll)
assert all(x > 0.9 for x in c.downwelling_correlations(reversed_rolls, SUMMARY, W))

# P(z) linear; a line and a parabola's R²; rank correlations.
assert c.hydrostatic_linearity({"z": zs, "pressure": np.maximum(0, 6 * (8 - zs))}) > 0.999
assert c.r_squared(zs, 2 * zs + 1) > 1 - 1e-12 and c.r_squared(zs - 7, (zs - 7) ** 2) < 0.1
assert abs(c.rank_correlation(np.arange(5), np.arange(5) ** 2) - 1) < 1e-12
assert abs(c.rank_correlation(np.arange(5), -np.arange(5.0)) + 1) < 1e-12

# The paper's law and its inverse; χ² survival at textbook quantiles.
assert abs(c.i_of_mu(c.mu_of_i(0.3, 0.0046, 0.479, 0.13), 0.0046, 0.479, 0.13) - 0.3) < 1e-12
assert math.isnan(c.i_of_mu(0.5, 0.0046, 0.479, 0.13))
for chi2, dof in ((3.841, 1), (5.991, 2), (7.815, 3), (9.488, 4)):
    assert abs(c.chi2_survival(chi2, dof) - 0.05) < 1e-3, (chi2, dof)

# Steady within a distance: the distance at the start of the steady stretch, or the run's last one.
series = {"time": np.arange(0, 1000.0, 0.5), "distance": 2 * np.arange(0, 1000.0, 0.5)}
assert c.steady_distance(series, SUMMARY, 200) == (800.0, True)
assert c.steady_distance(series, dict(SUMMARY, window_started_steady=(0, 0, "")), 200) == (1999.0, False)

# A row: its status carries the run's steadiness; a claim about several runs names the runs that fail.
table = cp.Table()
table.add("q", 1, 1.0, "", True, steady=False)
table.add("q2", 1, 2.0, "", False, steady=False)
assert [r[4] for r in table.rows] == ["pass (not steady)", "FAIL (not steady)"]
assert table.count("pass") == 1 and table.count("FAIL") == 1
flows = dict(SUMMARY, regime=(0, 0, "convective"))
runs = [("a19", "main", 19.0, flows), ("a20", "main", 20.0, dict(flows, steady=(0, 0, ""))),
        ("a21", "main", 21.0, dict(flows, regime=(0, 0, "stopped")))]  # a pile at rest: no flow the claim is about
table = cp.Table()
cp.each(table, "claim", "> 0", "", runs, lambda n, a, s: a - 19.5, lambda v: v > 0, lambda v: f"{v:+.1f}")
assert table.rows[0][4] == "FAIL (not steady)" and "fails at 19°" in table.rows[0][2], table.rows[0]
assert "21°" not in table.rows[0][2], table.rows[0]

# The roll claim checks the sense: a pair of the opposite sense fails, the paper's passes.
_, passes, _ = cp.CLAIM_TESTS["rolls"]
pair = {"rolls_present": (1, 0, ""), "roll_amplitude": (0.03, 0.001, ""), "regime": (0, 0, "convective")}
assert passes(pair, {}) and not passes(dict(pair, roll_amplitude=(-0.03, 0.001, "")), {})
assert not passes(dict(pair, rolls_present=(0, 0, "")), {})

# The convective parameters compare only when the law describes the points and the set is physical.
m = {"sigmas": 2.0, "chi2_p": 0.001, "convective": {"mu_s": 0.0046, "mu_2": 0.479, "I_0": 0.13,
                                                    "rounding": {"mu_s": 5e-5, "mu_2": 5e-4, "I_0": 5e-3}}}
good = {"convective.mu_s": (0.005, 0.001, ""), "convective.mu_2": (0.48, 0.002, ""), "convective.I_0": (0.13, 0.004, ""),
        "convective.mu_i_chi2": (2.0, 0, "2 degrees of freedom")}
for fits, expected in ((good, "pass"), (dict(good, **{"convective.mu_i_chi2": (50.0, 0, "2 degrees of freedom")}), "FAIL"),
                       (dict(good, **{"convective.mu_s": (-0.03, 0.02, "")}), "FAIL")):
    table = cp.Table()
    cp.convective_parameter_rows(table, m, fits)
    assert table.rows[1][4] == expected, (fits, table.rows)
print("claims: every kind of the referee's rows passes on what the paper describes and fails on its opposite")
