#!/usr/bin/python3
"""flatchute-export's trajectories opened by the programs their users open them with (issue 42), on a
small run on a bumpy base (mobile grains type 1, the base's fixed grains type 2):
- LAMMPS (Debian's lmp): `read_dump ... add keep box yes` takes every grain with its own id (ours + 1),
  `rerun` steps through every frame, and the atoms it writes back are the dump's last frame, ids,
  positions and velocities to the last digit;
- the round trip flatchute → LAMMPS → flatchute: the last snapshot as a data file
  (`flatchute-export --format lammps-data`), read and written again by LAMMPS (`read_data`,
  `write_data`), is a run's start (`initial.file` *.data): the same ids, diameters, positions,
  velocities and angular velocities (to 2·10⁻¹⁶ relative: LAMMPS writes 16 significant digits), and
  the input written beside the data file (state.in) runs it in LAMMPS;
- the same atoms as LAMMPS dumps them (`write_dump custom id type x y z vx vy vz omegax omegay omegaz
  diameter`) are a run's start too (`initial.file` *.dump);
- ASE (python3-ase): `ase.io.read(..., index=":")` reads every frame of the extended XYZ, every grain a
  dummy atom X, with its id, type, position, velocity and angular velocity those of the dump.
Each part runs when its program is installed (make test-clients installs them); exit 77 (skipped) when
neither is. Run by CTest: clients_check.py BUILD_DIR."""
import os
import shutil
import subprocess
import sys

import numpy as np

build = os.path.abspath(sys.argv[1])
has_lammps = shutil.which("lmp") is not None
try:
    import ase.io
    has_ase = True
except ImportError:
    has_ase = False
if not has_lammps and not has_ase:
    print("neither LAMMPS (lmp) nor ASE is installed: skipped (make test-clients installs them)")
    sys.exit(77)

work = os.path.join(build, "test-scratch", "clients")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
run = os.path.join(work, "run")
subprocess.run([os.path.join(build, "bin", "flatchute-sim"), "--set", "geometry.length=6", "--set", "geometry.width=8",
                "--set", 'geometry.base="bumpy"', "--set", "run.duration=1", "--set", "output.snapshot_every=0.5",
                "--set", "output.checkpoint_every=1", "--set", "initial.drop_height=0.8", "--quiet", "--out", run],
               check=True)
for fmt in ("lammps-dump", "xyz", "lammps-data"):
    subprocess.run([os.path.join(build, "bin", "flatchute-export"), run, "--format", fmt], check=True,
                   capture_output=True)


def dump_frames(path):
    """[(step, {column: array})] of a LAMMPS text dump."""
    frames, lines = [], open(path).read().split("\n")
    k = 0
    while k < len(lines) and lines[k].startswith("ITEM: TIMESTEP"):
        step, n = int(lines[k + 1]), int(lines[k + 3])
        names = lines[k + 8].split()[2:]
        rows = np.array([[float(v) for v in lines[k + 9 + i].split()] for i in range(n)])
        frames.append((step, {name: rows[:, c] for c, name in enumerate(names)}))
        k += 9 + n
    return frames


ours = dump_frames(os.path.join(run, "trajectory.dump"))
last = ours[-1][1]
types = set(last["type"].astype(int))
assert types == {1, 2} and last["id"].min() == 1, (types, last["id"].min())
done = []
if has_lammps:
    script = f"""units lj
atom_style sphere
boundary p f f
region box block 0 6 0 8 0 30
create_box 2 box
read_dump {run}/trajectory.dump {ours[-1][0]} x y z vx vy vz add keep box yes
rerun {run}/trajectory.dump dump x y z vx vy vz
write_dump all custom {work}/back.dump id x y z vx vy vz modify sort id format float %.17g
"""
    with open(os.path.join(work, "in.check"), "w") as f:
        f.write(script)
    out = subprocess.run(["lmp", "-in", "in.check", "-log", "none"], cwd=work, capture_output=True, text=True)
    assert out.returncode == 0 and "ERROR" not in out.stdout, out.stdout[-2000:] + out.stderr[-2000:]
    assert f"{len(last['id'])} atoms added" in out.stdout, out.stdout[-2000:]
    assert f"for {len(ours)} steps with {len(last['id'])} atoms" in out.stdout, "rerun did not read every frame"
    back = dump_frames(os.path.join(work, "back.dump"))[-1][1]
    order = np.argsort(last["id"])
    assert np.array_equal(back["id"], last["id"][order]), "LAMMPS renumbered the grains"
    for column in ("x", "y", "z", "vx", "vy", "vz"):
        assert np.array_equal(back[column], last[column][order]), column
    done.append(f"LAMMPS read_dump kept {len(back['id'])} ids and values, rerun read {len(ours)} frames")
    with open(os.path.join(work, "in.data"), "w") as f:
        f.write(f"units lj\natom_style sphere\nboundary p f f\nread_data {run}/state.data\nwrite_data {work}/back.data\n"
                f"write_dump all custom {work}/state.dump id type x y z vx vy vz omegax omegay omegaz diameter "
                f"modify sort id format float %.17g\n")
    out = subprocess.run(["lmp", "-in", "in.data", "-log", "none"], cwd=work, capture_output=True, text=True)
    assert out.returncode == 0 and "ERROR" not in out.stdout, out.stdout[-2000:]
    import h5py
    snapshots = sorted(os.listdir(os.path.join(run, "snapshots")))
    kept = []
    for start in ("back.data", "state.dump"):  # LAMMPS's write_data, and its write_dump of the same atoms
        again = os.path.join(work, "from_" + start.replace(".", "_"))
        subprocess.run([os.path.join(build, "bin", "flatchute-sim"), "--set", "geometry.length=6", "--set",
                        "geometry.width=8", "--set", 'geometry.base="bumpy"', "--set", "initial.kind=file", "--set",
                        f"initial.file={work}/{start}", "--set", "run.duration=0.5", "--set", "output.snapshot_every=0.5",
                        "--set", "output.checkpoint_every=0.5", "--quiet", "--out", again], check=True)
        with h5py.File(os.path.join(run, "snapshots", snapshots[-1])) as a, \
                h5py.File(os.path.join(again, "snapshots", "snap_000000.h5")) as b:
            first, second = np.argsort(a["/grains/id"][:]), np.argsort(b["/grains/id"][:])
            assert np.array_equal(a["/grains/id"][:][first], b["/grains/id"][:][second]), (start, "ids")
            for name in ("diameter", "position", "velocity", "angular_velocity"):
                x, y = a[f"/grains/{name}"][:][first], b[f"/grains/{name}"][:][second]
                assert np.allclose(x, y, rtol=2e-16, atol=1e-300), (start, name, np.abs(x - y).max())
            kept.append(sum(np.array_equal(a[f"/grains/{n}"][:][first], b[f"/grains/{n}"][:][second])
                            for n in ("diameter", "position", "velocity", "angular_velocity")))
    # The input written beside the data file runs it in LAMMPS.
    with open(os.path.join(run, "go.in"), "w") as f:
        f.write("include state.in\nrun 200\n")
    out = subprocess.run(["lmp", "-in", "go.in", "-log", "none"], cwd=run, capture_output=True, text=True)
    assert out.returncode == 0 and "ERROR" not in out.stdout and "for 200 steps" in out.stdout, out.stdout[-2000:]
    done.append(f"flatchute → LAMMPS (write_data, write_dump) → flatchute kept {len(first)} ids and every value "
                f"({kept[0]} and {kept[1]} of 4 arrays bit for bit)")
if has_ase:
    frames = ase.io.read(os.path.join(run, "trajectory.xyz"), index=":")
    assert len(frames) == len(ours), (len(frames), len(ours))
    for atoms, (_, dump) in zip(frames, ours):
        assert set(atoms.get_chemical_symbols()) == {"X"}, set(atoms.get_chemical_symbols())
        assert np.array_equal(atoms.arrays["id"] + 1, dump["id"]) and np.array_equal(atoms.arrays["type"], dump["type"])
        assert np.array_equal(atoms.get_positions(), np.stack([dump["x"], dump["y"], dump["z"]], 1)), "positions"
        assert np.array_equal(atoms.arrays["velo"], np.stack([dump["vx"], dump["vy"], dump["vz"]], 1)), "velocities"
        assert np.array_equal(atoms.arrays["omega"], np.stack([dump["omegax"], dump["omegay"], dump["omegaz"]], 1))
    done.append(f"ASE read {len(frames)} frames of {len(frames[0])} dummy atoms X with their ids and types")
print("; ".join(done))
