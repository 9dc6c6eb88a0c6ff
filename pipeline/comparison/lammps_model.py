"""The paper's contact model as LAMMPS's gran/hooke/history and wall/gran hooke/history take it, read
from a resolved flatchute configuration (its contact tables, angle, gravity, dt); flatchute states as
LAMMPS data files, and LAMMPS's grains as flatchute snapshots: one place for the benchmark, the
two-body reference of the LAMMPS variant (tests/lammps/) and the side-by-side comparison
(pipeline/comparison/runner.py).

Units are flatchute's reduced units (D, m, g): LAMMPS runs with `units lj` and these numbers.
"""
import math
import os
import shutil
import subprocess
import tomllib

from pipeline import ROOT

# LAMMPS's damping is γ·m_eff with a constant γ (1/time); flatchute's is c·sqrt(m_eff), so that every pair
# restitutes e exactly. They agree at the reference pair: two grains of diameter D (m_eff = 1/2), or one on
# a wall (m_eff = 1); flatchute's `contact.model.damping = "mean_pair"` makes the same choice.
REFERENCE_MASS = {"grain_grain": 0.5, "grain_wall": 1.0}
# A grain of diameter D has mass 1: LAMMPS's mass is density · π d³/6.
DENSITY = 6 / math.pi
# LAMMPS's own neighbour skin (D) in every input of the project: a LAMMPS setting, not the model's.
NEIGHBOUR_SKIN = 0.3
LAMMPS_INPUTS = os.path.join(ROOT, "pipeline", "lammps")


def resolved_config(sim, config, sets=()):
    """The configuration flatchute-sim resolves from the file `config` and its `--set KEY=VALUE`
    overrides (its --print-config), as a dict: what a flatchute run of those settings simulates."""
    command = [sim, "--config", config, *[a for s in sets for a in ("--set", s)], "--print-config"]
    return tomllib.loads(subprocess.run(command, capture_output=True, text=True, check=True).stdout)


def law(contact, m_eff):
    """(kt, gamma_n, gamma_t) in LAMMPS's units for one contact table of a resolved config (k_n, e_n,
    e_t: the paper's Table I by default), matched at the effective mass m_eff."""
    kn, ln_en, ln_et = contact["stiffness_normal"], math.log(contact["restitution_normal"]), math.log(contact["restitution_tangential"])
    kt = 2 * kn * (math.pi ** 2 + ln_et ** 2) / (7 * (math.pi ** 2 + ln_en ** 2))
    root = math.sqrt(kn / (math.pi ** 2 + ln_en ** 2))
    gn = 2 * (-ln_en) * root / math.sqrt(m_eff)
    gt = (4 / 7) * (-ln_et) * root / math.sqrt(m_eff)
    return kt, gn, gt


def lammps_variables(config):
    """The -var arguments every LAMMPS input of the project reads (contacts, walls' laws, gravity),
    from a resolved flatchute config (resolved_config, or a run's config.toml)."""
    values = {}
    for table, suffix in (("grain_grain", ""), ("grain_wall", "w")):
        contact = config["contact"][table]
        kt, gn, gt = law(contact, REFERENCE_MASS[table])
        values.update({f"kn{suffix}": contact["stiffness_normal"], f"kt{suffix}": kt, f"gn{suffix}": gn,
                       f"gt{suffix}": gt, f"mu{suffix}": contact["friction"]})
    geometry = config["geometry"]
    th = math.radians(geometry["angle_deg"])
    values.update({"g": geometry["gravity"], "gx": math.sin(th), "gz": -math.cos(th)})
    args = []
    for k, v in values.items():
        args += ["-var", k, repr(float(v))]
    return args


def mpirun_lmp():
    """LAMMPS on one MPI rank (Debian's lmp is an MPI build; as root, mpirun needs --allow-run-as-root)."""
    return ["mpirun", "--allow-run-as-root", "--bind-to", "none", "-np", "1", shutil.which("lmp") or "lmp"]


def channel_command(config, data, steps, series, series_every, screen="none"):
    """LAMMPS running the channel of a resolved config (pipeline/lammps/channel.lmp) from the data file
    `data` for `steps` steps of its dt, its series every `series_every` steps into `series`."""
    geometry = config["geometry"]
    return mpirun_lmp() + [
        "-in", os.path.join(LAMMPS_INPUTS, "channel.lmp"), "-log", "none", "-screen", screen,
        "-var", "data", data, "-var", "model", os.path.join(LAMMPS_INPUTS, "model.lmp"),
        "-var", "ybound", "f" if geometry["side_walls"] else "p", "-var", "width", repr(float(geometry["width"])),
        "-var", "skin", repr(NEIGHBOUR_SKIN), "-var", "dt", repr(float(config["integration"]["dt"])),
        "-var", "steps", str(steps), "-var", "series_every", str(series_every), "-var", "series", series,
    ] + lammps_variables(config)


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
