#!/usr/bin/python3
"""A preset's run and group names become file names, make targets and CSV cells: make_runs.py refuses,
by name and before writing anything, one that is not 1–64 letters, digits, '-' or '_' starting with a
letter or digit (`-rf`, `a;b`, `$(shell x)`, `../x`, 300 characters, a comma), and a preset name that is
not a plain file name. Run by CTest."""
import os
import subprocess
import sys
import tempfile

script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "pipeline", "make_runs.py")
root = tempfile.mkdtemp()
os.makedirs(os.path.join(root, "data", "presets"))


def make_runs(preset, run_name, group="main"):
    with open(os.path.join(root, "data", "presets", "p.toml"), "w") as f:
        f.write(f'[[run]]\nname = "{run_name}"\ngroup = "{group}"\nset = {{ "geometry.angle_deg" = 21.0 }}\n')
    return subprocess.run([sys.executable, script, preset, "--root", root], capture_output=True, text=True)


ok = make_runs("p", "a21")
assert ok.returncode == 0, ok.stderr
assert os.path.exists(os.path.join(root, "data", "runs", "p", "a21.toml"))
for bad in ("-rf", "a;touch x", "$(shell touch x)", "../x", "x" * 300, "a,b", "", "a b", "é"):
    for field in ("name", "group"):
        r = make_runs("p", bad, "main") if field == "name" else make_runs("p", "a22", bad)
        assert r.returncode != 0 and "is not allowed" in r.stderr, (field, bad, r.stderr)
        assert not os.path.exists(os.path.join(root, "data", "runs", "p", "a22.toml")), (field, bad)
for bad in ("../../x", "a;b", "-rf"):
    r = subprocess.run([sys.executable, script, "--root", root, "--", bad], capture_output=True, text=True)
    assert r.returncode != 0 and "is not allowed" in r.stderr, (bad, r.stderr)
assert not os.path.exists(os.path.join(root, "x")) and not os.path.exists("x")
print("preset names: 9 bad run names and groups and 3 bad preset names refused, nothing written")
