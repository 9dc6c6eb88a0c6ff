#!/usr/bin/python3
"""LAMMPS's trajectories of the two-body scenarios, the reference of flatchute's LAMMPS variant.

Each scenario is a flatchute run description (tests/data/lammps/NAME.toml, with every key of
`contact.model` set to LAMMPS's reading) and its grains (NAME.csv). This script gives the same grains
to LAMMPS (Debian's `lmp`, gran/hooke/history + wall/gran hooke/history, pipeline/lammps/model.lmp)
and writes its dump, every 10 steps: id, position, velocity, angular velocity, in reduced units
(D, sqrt(gD), sqrt(g/D)). tests/unit/test_lammps_variant.cpp compares flatchute with these dumps.

    tests/lammps/make_reference.py [--out DIR] [--build BUILD]   # default: tests/data/lammps (the committed dumps)
    tests/lammps/make_reference.py --check          # regenerate in a scratch folder, compare with the
                                                    # committed dumps to 1e-12; exit 77 without lmp
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "tests", "data", "lammps")
from pipeline.comparison.lammps_model import LAMMPS_INPUTS, lammps_variables, mpirun_lmp, resolved_config, write_lammps_data  # noqa: E402,E501

SCENARIOS = ["normal", "oblique", "walls", "rolling", "perched"]
DUMP_EVERY = 10
SKIPPED = 77  # CTest's SKIP_RETURN_CODE for the --check test


def run_scenario(sim, name, out):
    # The scenario as flatchute resolves it (its defaults filled in): geometry, dt, contact tables, gravity.
    cfg = resolved_config(sim, os.path.join(DATA, f"{name}.toml"), [f'initial.file="{os.path.join(DATA, name)}.csv"'])
    with open(os.path.join(DATA, f"{name}.csv")) as f:
        rows = list(csv.DictReader(f))
    geometry, dt = cfg["geometry"], cfg["integration"]["dt"]
    steps = round(cfg["run"]["duration"] / dt)
    work = tempfile.mkdtemp(prefix=f"lammps-{name}-")
    data = os.path.join(work, "grains.data")
    column = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    write_lammps_data(data, column("diameter"), list(zip(column("x"), column("y"), column("z"))),
                      list(zip(column("vx"), column("vy"), column("vz"))),
                      list(zip(column("wx"), column("wy"), column("wz"))),
                      geometry["length"], geometry["width"], 20.0, f"two-body scenario {name}")
    dump = os.path.join(out, f"{name}.dump")
    cmd = mpirun_lmp() + ["-in", os.path.join(HERE, "two_body.lmp"), "-log", "none", "-screen", "none",
                          "-var", "data", data, "-var", "model", os.path.join(LAMMPS_INPUTS, "model.lmp"),
                          "-var", "dump", dump, "-var", "every", str(DUMP_EVERY), "-var", "steps", str(steps),
                          "-var", "dt", repr(dt), "-var", "width", repr(geometry["width"]),
                          "-var", "ybound", "f" if geometry["side_walls"] else "p"] + lammps_variables(cfg)
    subprocess.run(cmd, check=True, cwd=work, env=dict(os.environ, OMP_NUM_THREADS="1"))
    shutil.rmtree(work)
    return dump


def read_dump(path):
    """{step: {id: [x, y, z, vx, vy, vz, wx, wy, wz]}} of a LAMMPS custom dump."""
    frames, lines = {}, open(path).read().split("\n")
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            frames[step] = {int(l.split()[0]): [float(v) for v in l.split()[1:]] for l in lines[k + 9:k + 9 + n]}
            k += 9 + n
        else:
            k += 1
    return frames


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=DATA)
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="the build whose flatchute-sim resolves the scenarios")
    args = ap.parse_args()
    lmp = shutil.which("lmp")
    if not lmp:
        print("LAMMPS (lmp) is not installed (Debian package lammps): the committed dumps are not re-checked")
        sys.exit(SKIPPED if args.check else 1)
    out = tempfile.mkdtemp(prefix="lammps-reference-") if args.check else args.out
    worst = 0.0
    for name in SCENARIOS:
        dump = run_scenario(os.path.join(args.build, "bin", "flatchute-sim"), name, out)
        if args.check:
            ours, committed = read_dump(dump), read_dump(os.path.join(DATA, f"{name}.dump"))
            if ours.keys() != committed.keys():
                sys.exit(f"{name}: LAMMPS wrote steps {sorted(ours)[:3]}..., the committed dump has others")
            for step, grains in committed.items():
                for gid, values in grains.items():
                    for a, b in zip(values, ours[step][gid]):
                        worst = max(worst, abs(a - b) / max(1.0, abs(b)))
        print(f"{name}: {dump}")
    if args.check:
        shutil.rmtree(out)
        print(f"largest difference from the committed dumps: {worst:.3g} (relative, or absolute below 1)")
        sys.exit(0 if worst <= 1e-12 else 1)


if __name__ == "__main__":
    main()
