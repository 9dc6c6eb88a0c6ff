"""The paper's contact model as LAMMPS's gran/hooke/history and wall/gran hooke/history take it, and
flatchute states as LAMMPS data files: one place for the benchmark, the two-body reference of the
LAMMPS variant (tests/lammps/) and the side-by-side comparison (pipeline/compare_lammps.py).

Units are flatchute's reduced units (D, m, g): LAMMPS runs with `units lj` and these numbers.
"""
import math

# The paper's Table I, and the table of flatchute's defaults (data/presets/channel.toml).
GRAIN_GRAIN = {"kn": 2e5, "en": 0.972, "et": 0.25, "mu": 0.33}
GRAIN_WALL = {"kn": 2e5, "en": 0.8, "et": 0.35, "mu": 0.596}
# LAMMPS's damping is γ·m_eff with a constant γ (1/time); flatchute's is c·sqrt(m_eff), so that every pair
# restitutes e exactly. They agree at the reference pair: two grains of diameter D (m_eff = 1/2), or one on
# a wall (m_eff = 1); flatchute's `contact.model.damping = "mean_pair"` makes the same choice.
REFERENCE_MASS = {"gg": 0.5, "gw": 1.0}
# A grain of diameter D has mass 1: LAMMPS's mass is density · π d³/6.
DENSITY = 6 / math.pi


def law(p, m_eff):
    """(kt, gamma_n, gamma_t) in LAMMPS's units for the inputs p, matched at the effective mass m_eff."""
    ln_en, ln_et = math.log(p["en"]), math.log(p["et"])
    kt = 2 * p["kn"] * (math.pi ** 2 + ln_et ** 2) / (7 * (math.pi ** 2 + ln_en ** 2))
    root = math.sqrt(p["kn"] / (math.pi ** 2 + ln_en ** 2))
    gn = 2 * (-ln_en) * root / math.sqrt(m_eff)
    gt = (4 / 7) * (-ln_et) * root / math.sqrt(m_eff)
    return kt, gn, gt


def contact_parameters():
    return {"gg": law(GRAIN_GRAIN, REFERENCE_MASS["gg"]), "gw": law(GRAIN_WALL, REFERENCE_MASS["gw"])}


def lammps_variables(theta_deg, gravity=1.0):
    """The -var arguments every LAMMPS input of the project reads: contacts, walls' laws and gravity."""
    p = contact_parameters()
    kt, gn, gt = p["gg"]
    ktw, gnw, gtw = p["gw"]
    th = math.radians(theta_deg)
    values = {"kn": GRAIN_GRAIN["kn"], "kt": kt, "gn": gn, "gt": gt, "mu": GRAIN_GRAIN["mu"],
              "knw": GRAIN_WALL["kn"], "ktw": ktw, "gnw": gnw, "gtw": gtw, "muw": GRAIN_WALL["mu"],
              "g": gravity, "gx": math.sin(th), "gz": -math.cos(th)}
    args = []
    for k, v in values.items():
        args += ["-var", k, repr(float(v))]
    return args


def write_lammps_data(path, diameter, position, velocity, angular_velocity, length, width, top, title):
    """A LAMMPS data file (atom_style sphere) of the grains, ids 1..N in the given order."""
    lines = [title, "", f"{len(diameter)} atoms", "1 atom types", "",
             f"0 {length!r} xlo xhi", f"0 {width!r} ylo yhi", f"0 {top!r} zlo zhi", "", "Atoms # sphere", ""]
    for i, d in enumerate(diameter):
        x = position[i]
        lines.append(f"{i + 1} 1 {float(d)!r} {DENSITY!r} {float(x[0])!r} {float(x[1])!r} {float(x[2])!r}")
    lines += ["", "Velocities", ""]
    for i in range(len(diameter)):
        v, w = velocity[i], angular_velocity[i]
        lines.append(f"{i + 1} " + " ".join(repr(float(c)) for c in (*v, *w)))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return len(diameter)


def write_lammps_data_from_snapshot(snapshot, path, length, width):
    """A flatchute HDF5 snapshot (or grain file in that layout) as a LAMMPS data file."""
    import h5py
    with h5py.File(snapshot, "r") as f:
        d = f["/grains/diameter"][:]
        x = f["/grains/position"][:]
        v = f["/grains/velocity"][:]
        w = f["/grains/angular_velocity"][:]
    top = max(40.0, float(x[:, 2].max()) + 5)
    return write_lammps_data(path, d, x, v, w, length, width, top, "flatchute state")
