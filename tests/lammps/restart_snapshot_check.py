#!/usr/bin/python3
"""LAMMPS's grains as flatchute snapshots (pipeline/comparison/lammps_model.py, used by the comparison's maps):
a snapshot of ours given to LAMMPS as a data file, written by LAMMPS as a restart, dumped by
pipeline/lammps/restart_dump.lmp and converted back must hold the same grains to the last bit, and
flatchute-analyze must measure it as it measures the original. Exit 77 (skipped) without lmp.

    tests/lammps/restart_snapshot_check.py BUILD_DIR
"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

from pipeline.comparison.lammps_model import (LAMMPS_INPUTS, mpirun_lmp, write_lammps_data_from_snapshot,
                                              write_snapshot_from_lammps_dump)
from pipeline.results import read_summary

lmp = shutil.which("lmp")
if lmp is None:
    print("lmp is not installed: skipped")
    sys.exit(77)
build = sys.argv[1]
work = os.path.join(build, "test-scratch", "lammps_restart_snapshot")
shutil.rmtree(work, ignore_errors=True)
ours = os.path.join(work, "ours")
sets = ["geometry.length=6", "geometry.width=10", "grains.mass_holdup=2", "geometry.angle_deg=20",
        "run.duration=3", "output.snapshot_every=1", "output.checkpoint_every=1", "averaging.sample_every=0"]
subprocess.run([os.path.join(build, "bin", "flatchute-sim"), "--out", ours, "--quiet", "--threads", "1"]
               + [a for s in sets for a in ("--set", s)], check=True)
theirs = os.path.join(work, "theirs")
os.makedirs(os.path.join(theirs, "snapshots"))
shutil.copy(os.path.join(ours, "config.toml"), theirs)
shutil.copy(os.path.join(ours, "series.csv"), theirs)
lammps = mpirun_lmp() + ["-log", "none", "-screen", "none"]
data, restart, dump = (os.path.join(work, n) for n in ("state.data", "state.restart", "dump.txt"))
for index in (2, 3):  # the analysis window t = 2 … 3
    original = os.path.join(ours, "snapshots", f"snap_{index:06d}.h5")
    with h5py.File(original, "r") as f:
        config = f.attrs["config"]
        grains = {k: f[f"/grains/{k}"][:] for k in ("diameter", "position", "velocity", "angular_velocity")}
    write_lammps_data_from_snapshot(original, data, 6.0, 10.0)
    with open(os.path.join(work, "write_restart.lmp"), "w") as f:
        f.write(f"units lj\natom_style sphere\nboundary p f f\nread_data {data}\n"
                f"reset_timestep {index * 10000}\nwrite_restart {restart}\n")
    subprocess.run(lammps + ["-in", os.path.join(work, "write_restart.lmp")], check=True)
    subprocess.run(lammps + ["-in", os.path.join(LAMMPS_INPUTS, "restart_dump.lmp"),
                             "-var", "restart", restart, "-var", "dump", dump], check=True)
    converted = os.path.join(theirs, "snapshots", f"snap_{index:06d}.h5")
    assert write_snapshot_from_lammps_dump(dump, converted, config, float(index)) == index * 10000
    with h5py.File(converted, "r") as f:
        ids = f["/grains/id"][:]
        assert (ids == np.arange(1, len(grains["diameter"]) + 1)).all(), "LAMMPS's ids are the original rows + 1"
        for k, v in grains.items():
            assert np.array_equal(f[f"/grains/{k}"][:], v), f"{k} differs after the round trip"

for run in (ours, theirs):
    subprocess.run([os.path.join(build, "bin", "flatchute-analyze"), run, "--source", "snapshots", "--from", "2",
                    "--blocks", "1"], check=True, stdout=subprocess.DEVNULL)
a, b = (read_summary(os.path.join(r, "analysis", "summary.csv")) for r in (ours, theirs))
# What the maps table shows; the wall forces (not in a dump) also shape P(z), H_p and μ̂_W, not measured from LAMMPS.
for q in ("bulk_packing_fraction", "layering", "roll_amplitude", "roll_blocks_same_sign", "kinetic_energy", "regime"):
    same_value = a[q][0] == b[q][0] or (np.isnan(a[q][0]) and np.isnan(b[q][0]))
    assert same_value and a[q][2] == b[q][2], f"{q}: {a[q]} against {b[q]}"  # the value, and its note (a label)
print(f"{len(ids)} grains through LAMMPS's restart and back, bit for bit; flatchute-analyze measures the same "
      f"ν̄ ({b['bulk_packing_fraction'][0]:.6g}) and layering from both")
