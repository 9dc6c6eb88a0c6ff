"""The paper's contact model as LAMMPS's gran/hooke/history and wall/gran hooke/history take it,
flatchute states as LAMMPS data files, and LAMMPS's grains as flatchute snapshots: one place for the
benchmark, the two-body reference of the LAMMPS variant (tests/lammps/) and the side-by-side
comparison (pipeline/compare_lammps.py).

Units are flatchute's reduced units (D, m, g): LAMMPS runs with `units lj` and these numbers.
"""
import math
import os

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


def write_snapshot_from_lammps_dump(dump, path, config_text, time):
    """A LAMMPS text dump (`write_dump ... custom id diameter x y z vx vy vz omegax omegay omegaz`) as a
    flatchute snapshot (docs/snapshot-format.md), so that flatchute-analyze measures LAMMPS's grains as
    it measures ours. A dump holds no wall forces: the snapshot says they were averaged over 0 steps,
    and the analysis then leaves the wall quantities out."""
    import tomllib
    import h5py
    import numpy as np
    with open(dump) as f:
        lines = f.readlines()
    step = int(lines[lines.index("ITEM: TIMESTEP\n") + 1])
    columns = next(l for l in lines if l.startswith("ITEM: ATOMS")).split()[2:]
    if columns != ["id", "diameter", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"]:
        raise ValueError(f"{dump}: columns {columns}, not id diameter x y z vx vy vz omegax omegay omegaz")
    a = np.loadtxt(dump, skiprows=next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1, ndmin=2)
    config = tomllib.loads(config_text)
    length, width = config["geometry"]["length"], config["geometry"]["width"]
    bin_width, bin_height = config["output"]["wall_bin_width"], config["output"]["wall_bin_height"]
    position = a[:, 2:5].copy()
    position[:, 0] %= length  # between two re-neighbourings LAMMPS lets a grain leave the box by up to the skin
    with h5py.File(path + ".tmp", "w") as f:
        f.attrs.update({"format": "flatchute-snapshot", "format_version": np.int64(1), "config": config_text,
                        "units": "reduced units: length D; mass m; time sqrt(D/g); velocity sqrt(g D); angular velocity sqrt(g/D)",
                        "seed": np.int64(config["run"]["seed"]), "code_commit": "LAMMPS 20220106",
                        "code_dirty": np.int64(0), "step": np.int64(step), "time": float(time)})
        f["/grains/id"] = a[:, 0].astype(np.int64)
        f["/grains/diameter"] = a[:, 1]
        f["/grains/position"] = position
        f["/grains/velocity"] = a[:, 5:8]
        f["/grains/angular_velocity"] = a[:, 8:11]
        walls = f.create_group("walls")
        walls.attrs.update({"bin_width": float(bin_width), "steps_averaged": np.int64(0)})
        for name, extent in (("base", width), ("left", bin_height), ("right", bin_height)):
            bins = math.ceil(extent / bin_width)
            walls[f"{name}/normal_force"] = np.zeros((bins, 3))
            walls[f"{name}/tangential_force"] = np.zeros((bins, 3))
    os.replace(path + ".tmp", path)
    return step
