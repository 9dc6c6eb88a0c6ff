"""What the paper's qualitative claims measure on one run's committed tables (docs/check.md).

Each function takes the tables of flatchute-analyze (name -> numpy array, pipeline/results.py) or a
summary, and returns a number whose sign or size the claim is about; check_published.py compares it
with the claim. Heights and widths in D, velocities in sqrt(gD), stresses in mg/D².
"""
import math

import numpy as np

Z0 = 1.5            # top of the rolling layer (D): the paper's z0
I_TOP = 6.5         # ⟨I⟩ is averaged over z0 < z < 6.5 D (the paper's)
GRAIN_DENSITY = 6 / math.pi  # ρ_g: a grain of diameter D has mass m
DENSE = 0.05        # cells with ν below this are not part of the flow (flatchute-analyze's threshold)
WALL_LAYER = 2.5    # D: the side walls' own layers, left out of the free surface's shape


def value(summary, quantity):
    return summary[quantity][0]


def steady(summary):
    """False when the run flagged its window as not steady (its energy drifts, or the window began at
    averaging.latest_start before the steady-state test passed)."""
    return value(summary, "steady") == 1 and value(summary, "window_started_steady") == 1 \
        if "window_started_steady" in summary else value(summary, "steady") == 1


def in_bulk(z, summary):
    return (z > Z0) & (z < value(summary, "hydrostatic_height"))


def steady_distance(energy, summary, steady_interval):
    """(distance travelled along x when the energy became steady (D), True) — the start of the trailing
    stretch whose test opened the window — or (the distance at the run's end, False) when it never did.
    `energy`: flatchute-analyze's energy.csv (time, distance, kinetic_energy)."""
    t, x = energy["time"], energy["distance"]
    if value(summary, "window_started_steady") != 1:
        return float(x[-1]), False
    since = value(summary, "window_start") - steady_interval
    return float(np.interp(since, t, x)), True


def column_surface(nu_map, y, z):
    """The free surface z_s(y): in each column the highest cell whose ν is at least half the map's mean ν
    over the dense cells (the flow's own scale: a layered pack and a dilute convective top alike)."""
    level = 0.5 * nu_map[nu_map > DENSE].mean()
    surface = []
    for yj in np.unique(y):
        column = (y == yj) & (nu_map >= level)
        surface.append(z[column].max() if column.any() else np.nan)
    return np.unique(y), np.array(surface)


def surface_bulge(map_yz, width):
    """Centre minus edges of the free surface (D), from a parabola z_s = a + b (y − W/2)² fitted between the
    walls' own layers: > 0 convex (higher in the centre), < 0 concave."""
    ys, zs = column_surface(map_yz["packing_fraction"], map_yz["y"], map_yz["z"])
    keep = (ys > WALL_LAYER) & (ys < width - WALL_LAYER) & np.isfinite(zs)
    u = (ys[keep] - width / 2) ** 2
    b, _ = np.polyfit(u, zs[keep], 1)
    return float(-b * (width / 2 - WALL_LAYER) ** 2)


def inverted_density(profile_z, summary):
    """(ν_max, height of ν_max above z0) of the smoothed ν(z) in the bulk z0 < z < H_p: an inverted profile
    has its maximum well above the rolling layer."""
    z, nu = profile_z["z"], profile_z["packing_fraction_smoothed"]
    bulk = in_bulk(z, summary)
    k = np.argmax(np.where(bulk, nu, -np.inf))
    return float(nu[k]), float(z[k] - Z0)


def wall_layers(map_yz, summary, width, prominence=0.05):
    """How many side walls (0–2) have a layer of grains along them: ν(y), averaged over the bulk's
    heights, peaks within a grain of the wall and falls by `prominence` before 2.5 D."""
    y, z, nu = map_yz["y"], map_yz["z"], map_yz["packing_fraction"]
    bulk = in_bulk(z, summary)
    ys = np.unique(y)
    profile = np.array([nu[bulk & (y == yj)].mean() for yj in ys])
    count = 0
    for distance in (ys, width - ys):
        near, after = distance < 1.0, (distance >= 1.0) & (distance < WALL_LAYER)
        if near.any() and after.any() and profile[near].max() - profile[after].min() >= prominence:
            count += 1
    return count


def wall_friction_rise(wall_z, summary):
    """μ_W of the upper half of the bulk minus that of the lower half: > 0 when the walls' friction weakens
    with depth."""
    z, mu = wall_z["z"], wall_z["wall_friction"]
    h_p = value(summary, "hydrostatic_height")
    middle = 0.5 * (Z0 + h_p)
    lower, upper = (z > Z0) & (z < middle) & np.isfinite(mu), (z >= middle) & (z < h_p) & np.isfinite(mu)
    return float(mu[upper].mean() - mu[lower].mean())


def wall_support_share(profile_z, angle_deg):
    """The side walls' share of the weight above z0: 1 − P(z0) / (ρ_g g cos θ ∫_{z0}^∞ ν dz), with P(z) the
    analysis's (weight above minus the walls' vertical force, per base area), at the first bin centre above z0."""
    z, nu, pressure = profile_z["z"], profile_z["packing_fraction"], profile_z["pressure"]
    dz = z[1] - z[0]
    k = int(np.argmax(z > Z0))
    volume_above = nu[k + 1:].sum() * dz + nu[k] * (z[k] + dz / 2 - z[k])
    weight = GRAIN_DENSITY * math.cos(math.radians(angle_deg)) * volume_above
    return float(1 - pressure[k] / weight)


def centre_minus_sides(y, values, width):
    """Mean over the central third minus mean over the outer sixths (both walls)."""
    centre = (y > width / 3) & (y < 2 * width / 3)
    sides = (y < width / 6) | (y > 5 * width / 6)
    return float(np.nanmean(values[centre]) - np.nanmean(values[sides]))


def shear_layer_width(profile_y, width, level=0.95):
    """Width of the walls' shear layer as a fraction of W: the distance from each wall at which the
    z-averaged v_x(y) first reaches `level` of its largest value, the two walls' mean, over W."""
    y, vx = profile_y["y"], profile_y["vx"]
    reach = level * np.nanmax(vx)
    left = y[np.argmax(vx >= reach)]
    right = width - y[len(y) - 1 - np.argmax(vx[::-1] >= reach)]
    return float(0.5 * (left + right) / width)


def relative_spread(values):
    """RMS about the mean over the mean."""
    values = values[np.isfinite(values)]
    return float(np.sqrt(np.mean((values - values.mean()) ** 2)) / abs(values.mean()))


def bulk_temperature_spread(profile_z, summary):
    """Relative RMS of T(z) over the bulk, z0 + 0.5 D < z < H_p − 1 D (its top is the ballistic layer)."""
    z = profile_z["z"]
    bulk = (z > Z0 + 0.5) & (z < value(summary, "hydrostatic_height") - 1)
    return relative_spread(profile_z["temperature"][bulk])


def basal_over_bulk_temperature(profile_z, summary):
    """T of the basal layer over the mean T(z) of the bulk (z0 < z < H_p)."""
    z, t = profile_z["z"], profile_z["temperature"]
    return float(value(summary, "basal_temperature") / np.nanmean(t[in_bulk(z, summary)]))


def hottest_base_position(profile_y, width):
    """Where the basal layer's T(y) is largest, as |y − W/2| / W (0: the centre, 0.5: a wall)."""
    y, t = profile_y["y"], profile_y["temperature_base"]
    return float(abs(y[np.nanargmax(t)] - width / 2) / width)


def inertial_number_spread(profile_z):
    """Relative RMS of I(z) about ⟨I⟩ over z0 < z < 6.5 D."""
    z = profile_z["z"]
    return relative_spread(profile_z["inertial_number"][(z > Z0) & (z < I_TOP)])


def downwelling_correlations(map_yz, summary, width):
    """(corr(v_z, v_x), corr(v_z, ν)) over the bulk cells between the walls' own layers: both < 0 when the
    material moving down is faster and denser, as in the paper's rolls."""
    y, z = map_yz["y"], map_yz["z"]
    cells = in_bulk(z, summary) & (y > WALL_LAYER) & (y < width - WALL_LAYER) & (map_yz["packing_fraction"] > DENSE)
    vz = map_yz["vz"][cells]
    return (float(np.corrcoef(vz, map_yz["vx"][cells])[0, 1]), float(np.corrcoef(vz, map_yz["packing_fraction"][cells])[0, 1]))


def hydrostatic_linearity(profile_z, floor=0.2):
    """R² of a line through P(z) from z0 up to where P falls below `floor` × P(z0) (the H_p fit's range)."""
    z, p = profile_z["z"], profile_z["pressure"]
    p0 = np.interp(Z0, z, p)
    keep = (z >= Z0) & (p >= floor * p0)
    return r_squared(z[keep], p[keep])


def base_pressure_spread(profile_y, width):
    """Relative RMS of the base's pressure P_B(y) away from the walls (5 D < y < W − 5 D)."""
    y, p = profile_y["base_y"], profile_y["base_pressure"]
    return relative_spread(p[(y > 5) & (y < width - 5)])


def r_squared(x, y):
    """R² of the least-squares line through (x, y)."""
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (intercept + slope * x)
    return float(1 - np.sum(residual ** 2) / np.sum((y - y.mean()) ** 2))


def rank_correlation(x, y):
    """Spearman's ρ (no ties expected)."""
    rx, ry = np.argsort(np.argsort(x)), np.argsort(np.argsort(y))
    return float(np.corrcoef(rx, ry)[0, 1])


def mu_of_i(i, mu_s, mu_2, i_0):
    """The paper's law μ(I) = μ_s + (μ_2 − μ_s)/(1 + I_0/I)."""
    return mu_s + (mu_2 - mu_s) / (1 + i_0 / i)


def i_of_mu(mu, mu_s, mu_2, i_0):
    """The paper's law inverted: I = I_0 (μ − μ_s)/(μ_2 − μ), NaN outside μ_s < μ < μ_2."""
    return i_0 * (mu - mu_s) / (mu_2 - mu) if mu_s < mu < mu_2 else math.nan


def chi2_survival(chi2, dof):
    """P(χ²_dof ≥ chi2): the probability that points that do follow the law scatter this much. Exact for
    whole dof: Q(a, x) = Q(a − 1, x) + x^(a−1) e^(−x) / Γ(a), from Q(1, x) = e^(−x) or Q(½, x) = erfc(√x)."""
    if dof <= 0:
        return math.nan
    x = chi2 / 2
    a = 1.0 if dof % 2 == 0 else 0.5
    q = math.exp(-x) if dof % 2 == 0 else math.erfc(math.sqrt(x))
    while a < dof / 2:
        q += math.exp((a * math.log(x) if x > 0 else -math.inf) - x - math.lgamma(a + 1))
        a += 1
    return min(1.0, q)
