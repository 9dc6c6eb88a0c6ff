#!/usr/bin/python3
"""The XDMF sidecar opened by ParaView itself (issue 42): Debian's pvbatch (python3-paraview), under
xvfb-run, on a small run on a bumpy base. With the reader ParaView picks (Xdmf3ReaderS) and with the
legacy XDMFReader: every snapshot is a time step; at the last one there are three blocks, the grains
(one vertex cell a grain, with id, diameter, velocity and angular velocity), the base's fixed grains
(one cell each, with diameter) and the channel (the base and both side walls, three quadrilaterals).
Exit 77 (skipped) when pvbatch or xvfb-run is missing: make test-clients installs them.
Run by CTest: paraview_check.py BUILD_DIR."""
import json
import os
import shutil
import subprocess
import sys

import h5py

build = os.path.abspath(sys.argv[1])
if not shutil.which("pvbatch") or not shutil.which("xvfb-run"):
    print("ParaView (pvbatch) or xvfb-run is not installed: skipped (make test-clients installs them)")
    sys.exit(77)
work = os.path.join(build, "test-scratch", "paraview")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
run = os.path.join(work, "run")
subprocess.run([os.path.join(build, "bin", "flatchute-sim"), "--set", "geometry.length=6", "--set", "geometry.width=8",
                "--set", 'geometry.base="bumpy"', "--set", "run.duration=1", "--set", "output.snapshot_every=0.5",
                "--set", "initial.drop_height=0.8", "--quiet", "--threads", "1", "--out", run], check=True)
with h5py.File(os.path.join(run, "snapshots", "snap_000002.h5")) as f:
    grains, base = len(f["/grains/id"]), len(f["/base_grains/diameter"])
out = os.path.join(work, "seen.json")
probe = os.path.join(os.path.dirname(os.path.abspath(__file__)), "paraview_probe.py")
done = subprocess.run(["xvfb-run", "-a", "pvbatch", probe, os.path.join(run, "snapshots.xdmf"), out],
                      capture_output=True, text=True, timeout=240)
assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
seen = json.load(open(out))
want = [(grains, grains, ["angular_velocity", "diameter", "id", "velocity"]), (base, base, ["diameter"]), (12, 3, [])]
for reader in ("default", "legacy"):
    r = seen[reader]
    assert r["times"] == [0.0, 0.5, 1.0], (reader, r["times"])
    got = [(b["points"], b["cells"], b["arrays"]) for b in r["blocks"]]
    assert got == want, (reader, r["reader"], got, want)
    print(f"ParaView {r['reader']}: {len(r['times'])} time steps; {grains} grains, {base} base grains and the channel "
          f"(3 quadrilaterals), one cell each")
assert seen["default"]["reader"] == "Xdmf3ReaderS", seen["default"]["reader"]
