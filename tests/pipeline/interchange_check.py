#!/usr/bin/python3
"""What other programs open, checked with their readers (Debian's h5py, numpy, pandas) on a real run:
- flatchute-export's trajectories, read back by readers of this script's own (not the writer's code),
  against the snapshots read with h5py: every frame, every grain's id, position, velocity, angular
  velocity, radius; the box;
- the XDMF that ParaView opens: every data item names a dataset of its snapshot with its shape and
  type (the grains' id among them), and the channel's base and side walls are quadrilaterals on the
  box's faces;
- every HDF5 dataset has a `units` attribute, and string attributes read as text (str), not bytes;
- every CSV table reads with pandas.read_csv(path, comment="#") and numpy.genfromtxt(path,
  delimiter=",", names=True), with the header's columns and every row.
Run by CTest: interchange_check.py BUILD_DIR."""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

build = sys.argv[1]
work = os.path.join(build, "test-scratch", "interchange")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
run = os.path.join(work, "run")
subprocess.run([os.path.join(build, "bin", "flatchute-sim"), "--out", run, "--quiet", "--threads", "1",
                "--set", "geometry.length=6", "--set", "geometry.width=8", "--set", "geometry.base=\"bumpy\"",
                "--set", "geometry.angle_deg=23", "--set", "run.duration=0.4", "--set", "output.snapshot_every=0.1",
                "--set", "output.checkpoint_every=0.2", "--set", "initial.drop_height=0.8",
                # online averages from t = 0.1 in blocks of 0.1, so that averages.h5 and the checkpoint's
                # /averaging are written too
                "--set", "averaging.sample_every=0.1", "--set", "averaging.block=0.1", "--set", "averaging.start=0.1",
                "--set", "averaging.window=0.5", "--set", "output.series_every=0.1"], check=True)


def read_lammps_dump(path):
    """Frames as {step, box, columns: name -> array}: the header names the columns."""
    frames, lines, k = [], open(path).read().splitlines(), 0
    while k < len(lines):
        assert lines[k] == "ITEM: TIMESTEP", lines[k]
        step, n = int(lines[k + 1]), int(lines[k + 3])
        assert lines[k + 4].startswith("ITEM: BOX BOUNDS")
        box = [tuple(map(float, lines[k + 5 + a].split())) for a in range(3)]
        names = lines[k + 8].split()[2:]
        table = np.array([[float(v) for v in l.split()] for l in lines[k + 9:k + 9 + n]])
        frames.append({"step": step, "box": box, "bounds": lines[k + 4].split()[3:],
                       "columns": {name: table[:, c] for c, name in enumerate(names)}})
        k += 9 + n
    return frames


def read_extended_xyz(path):
    """Frames as {info, columns}: the Properties key says each column's name, type and width."""
    frames, lines, k = [], open(path).read().splitlines(), 0
    while k < len(lines):
        n = int(lines[k])
        info = {}
        for item in __import__("shlex").split(lines[k + 1]):
            key, _, value = item.partition("=")
            info[key] = value
        fields = info["Properties"].split(":")
        columns, c = {}, 0
        rows = [l.split() for l in lines[k + 2:k + 2 + n]]
        for name, kind, width in zip(fields[0::3], fields[1::3], fields[2::3]):
            width = int(width)
            values = [[r[c + j] for j in range(width)] for r in rows]
            columns[name] = values if kind == "S" else np.array(values, dtype=float if kind == "R" else int)
            c += width
        frames.append({"info": info, "columns": columns})
        k += 2 + n
    return frames


snaps = sorted(os.listdir(os.path.join(run, "snapshots")))
for fmt, ext in (("lammps-dump", "dump"), ("xyz", "xyz")):
    subprocess.run([os.path.join(build, "bin", "flatchute-export"), run, "--format", fmt], check=True)
    frames = (read_lammps_dump if ext == "dump" else read_extended_xyz)(os.path.join(run, f"trajectory.{ext}"))
    assert len(frames) == len(snaps), (len(frames), len(snaps))
    for frame, name in zip(frames, snaps):
        with h5py.File(os.path.join(run, "snapshots", name)) as f:
            ids, d = f["/grains/id"][:], f["/grains/diameter"][:]
            x, v, w = f["/grains/position"][:], f["/grains/velocity"][:], f["/grains/angular_velocity"][:]
        order = np.argsort(ids)
        c = frame["columns"]
        if ext == "dump":
            mobile = c["type"] == 1
            got_id, got_x = c["id"][mobile] - 1, np.stack([c["x"], c["y"], c["z"]], 1)[mobile]
            got_v = np.stack([c["vx"], c["vy"], c["vz"]], 1)[mobile]
            got_w = np.stack([c["omegax"], c["omegay"], c["omegaz"]], 1)[mobile]
            got_r = c["radius"][mobile]
            assert frame["box"][0] == (0.0, 6.0) and frame["box"][1] == (0.0, 8.0), frame["box"]
            assert frame["bounds"] == ["pp", "ff", "ff"], frame["bounds"]
            assert int((c["type"] == 2).sum()) > 0, "the bumpy base's grains are missing"
        else:
            assert all(s[0] == "X" for s in c["species"]), "species other than X"
            mobile = c["type"][:, 0] == 1
            got_id, got_x, got_v, got_w = c["id"][mobile][:, 0], c["pos"][mobile], c["velo"][mobile], c["omega"][mobile]
            got_r = c["radius"][mobile][:, 0]
            assert frame["info"]["pbc"] == "T F F" and frame["info"]["Lattice"].split()[:5:4] == ["6", "8"]
        assert np.array_equal(got_id, ids[order]), "ids"
        for got, want, what in ((got_x, x, "position"), (got_v, v, "velocity"), (got_w, w, "angular velocity")):
            assert np.array_equal(got, want[order]), what
        assert np.array_equal(got_r, 0.5 * d[order]), "radius"
    print(f"{fmt}: {len(frames)} frames read back, every grain as in its snapshot")

for name in ["snapshots/" + snaps[-1], "checkpoint.h5"] + (["averages.h5"] if os.path.exists(os.path.join(run, "averages.h5")) else []):
    with h5py.File(os.path.join(run, name)) as f:
        missing = []
        f.visititems(lambda n, o: missing.append(n) if isinstance(o, h5py.Dataset) and "units" not in o.attrs else None)
        assert not missing, f"{name}: datasets without units: {missing}"
        # Every real-valued attribute is a quantity with its units beside it; counts are integers.
        objects = [("/", f)]
        f.visititems(lambda n, o: objects.append((n, o)))
        for where, o in objects:
            for key, value in o.attrs.items():
                if getattr(value, "dtype", None) is not None and value.dtype.kind == "f":
                    assert isinstance(o.attrs.get(key + "_units"), str), f"{name}:{where} attribute {key} has no units"
        if "averaging" in f:
            assert f["averaging"].attrs["state"] in ("waiting", "averaging", "complete", "stopped"), name
        assert isinstance(f.attrs["format"], str), name
        assert "grains" not in f or isinstance(f["/grains/position"].attrs["units"], str), name
        assert f.attrs["format_version"] == 2, name
        if "time" in f.attrs:
            assert f.attrs["time_units"] == "sqrt(D/g)", name
        if "walls" in f:
            assert f["walls"].attrs["bin_width_units"] == "D", name
            assert f["walls"].attrs["steps_averaged"].dtype.kind == "i", name
print("HDF5: every dataset and attribute has its units; counts are integers; string attributes are text")

import xml.etree.ElementTree as ET  # noqa: E402
root = ET.parse(os.path.join(run, "snapshots.xdmf")).getroot()
steps = root.findall("./Domain/Grid[@Name='run']/Grid")
assert len(steps) == len(snaps), (len(steps), len(snaps))
for step in steps:
    names = [a.get("Name") for a in step.findall("Grid[@Name='grains']/Attribute")]
    assert names == ["id", "diameter", "velocity", "angular_velocity"], names
    for item in step.iter("DataItem"):
        if item.get("Format") != "HDF":
            continue
        file, dataset = item.text.split(":")
        with h5py.File(os.path.join(run, file)) as f:
            data = f[dataset]
            dims = tuple(int(n) for n in item.get("Dimensions").split())
            assert data.shape == dims, (file, dataset, data.shape, dims)
            kind = {"Int": "i", "Float": "f"}[item.get("NumberType")]
            assert data.dtype.kind == kind and data.dtype.itemsize == int(item.get("Precision")), (dataset, data.dtype)
channel = steps[-1].find("Grid[@Name='channel']")
corners = np.array(channel.find("Geometry/DataItem").text.split(), float).reshape(-1, 3)
quads = np.array(channel.find("Topology/DataItem").text.split(), int).reshape(-1, 4)
import tomllib  # noqa: E402
with h5py.File(os.path.join(run, "snapshots", snaps[-1])) as f:
    geometry = tomllib.loads(f.attrs["config"])["geometry"]
length, width = geometry["length"], geometry["width"]
faces = [np.ptp(corners[q], axis=0) for q in quads]
assert len(quads) == 3 and np.allclose(faces[0], [length, width, 0]), faces  # the base
assert all(np.isclose(f[0], length) and np.isclose(f[1], 0) and f[2] > 0 for f in faces[1:]), faces  # the walls
assert sorted(corners[quads[1:], 1].mean(axis=1)) == [0, width], "walls at y = 0 and y = W"
print(f"XDMF: {len(steps)} time steps with the grains' id, the base and both side walls")

import pandas  # noqa: E402
analysis = os.path.join(work, "analysis")
subprocess.run([os.path.join(build, "bin", "flatchute-analyze"), run, "--window", "0.3", "--out", analysis], check=True)
tables = [os.path.join(analysis, f) for f in sorted(os.listdir(analysis)) if f.endswith(".csv")]
tables.append(os.path.join(run, "series.csv"))
for path in tables:
    header = next(l for l in open(path) if not l.startswith("#")).strip().split(",")
    rows = sum(1 for l in open(path) if not l.startswith("#")) - 1
    frame = pandas.read_csv(path, comment="#")
    assert list(frame.columns) == header and len(frame) == rows, (path, list(frame.columns), len(frame))
    array = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert list(array.dtype.names) == header and array.size == rows, (path, array.dtype.names, array.size)
print(f"CSV: {len(tables)} tables read by pandas and numpy.genfromtxt with their headers and every row")

# A checkpoint of format version 1 (the averaging state as its index) still resumes, to the same bytes.
older, newer = os.path.join(work, "run_v1"), os.path.join(work, "run_v2")
for d in (older, newer):
    shutil.copytree(run, d)
with h5py.File(os.path.join(older, "checkpoint.h5"), "r+") as f:
    state = f["averaging"].attrs["state"]
    f["averaging"].attrs["state"] = np.int64(["waiting", "averaging", "complete", "stopped"].index(state))
    f.attrs["format_version"] = np.int64(1)
for d in (older, newer):
    subprocess.run([os.path.join(build, "bin", "flatchute-sim"), "--out", d, "--resume", "--quiet", "--threads", "1",
                    "--config", os.path.join(d, "config.toml"), "--set", "run.duration=0.6"], check=True)
assert open(os.path.join(older, "series.csv")).read() == open(os.path.join(newer, "series.csv")).read()
print("a format-1 checkpoint resumes to the bytes of a format-2 one")
