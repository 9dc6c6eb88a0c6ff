#!/usr/bin/python3
"""Every value of a preset is data, never code (issue 41). make_runs.py refuses, by name and before
writing anything, a run or group name that is not 1–64 letters, digits, '-' or '_' starting with a letter
or digit, a map choice that is not one of the preset's runs, an analysis window that is not a positive
number, a [set] key that is not a dotted key, a [fits.GROUP] key or `fitted` value it does not know (`fitted =
false`: the group gets no fits), and a preset name that is not a plain file name; a string
value holding quotes, newlines or Make and shell syntax is written as that string (the run file reads
back to it). Then `make runs`, `make -n figures` and `make -n simulations` on a copy of the project whose
preset holds each payload run nothing and write nothing outside the copy. Run by CTest."""
import os
import shutil
import subprocess
import sys
import tempfile
import tomllib

here = os.path.dirname(os.path.abspath(__file__))
project = os.path.abspath(os.path.join(here, "..", ".."))
script = os.path.join(project, "pipeline", "make_runs.py")
root = tempfile.mkdtemp()
os.makedirs(os.path.join(root, "data", "presets"))
canary = os.path.join(tempfile.mkdtemp(), "ran")  # a payload that runs creates it
PAYLOADS = [f"a;touch {canary};", f"$(shell touch {canary})", f"`touch {canary}`", f"a\n\ttouch {canary}",
            f"x' ; touch {canary} ; '", "../x", "-rf", "x" * 300, "a,b", "", "a b", "é", "$$(touch x)", "a#b"]


def toml_text(s):
    return '"' + "".join(f"\\u{ord(c):04X}" if ord(c) < 0x20 or c in '"\\' else c for c in s) + '"'


def write_preset(run="a21", group="main", extra="", set_line='"geometry.angle_deg" = 21.0'):
    with open(os.path.join(root, "data", "presets", "p.toml"), "w") as f:
        f.write(f'{extra}\n[[run]]\nname = {toml_text(run)}\ngroup = {toml_text(group)}\nset = {{ {set_line} }}\n')


def make_runs(preset="p"):
    return subprocess.run([sys.executable, script, preset, "--root", root], capture_output=True, text=True)


def refused(r, what):
    assert r.returncode != 0 and "is not allowed" in r.stderr, (what, r.returncode, r.stderr)
    assert not os.path.exists(os.path.join(root, "data", "runs", "p")), what


write_preset()
ok = make_runs()
assert ok.returncode == 0, ok.stderr
shutil.rmtree(os.path.join(root, "data", "runs"))
checked = 0
for bad in PAYLOADS:
    write_preset(run=bad), refused(make_runs(), ("run name", bad))
    write_preset(group=bad), refused(make_runs(), ("group", bad))
    for key in ("map_layered", "map_convective"):
        if bad:
            write_preset(extra=f"{key} = {toml_text(bad)}"), refused(make_runs(), (key, bad))
    if not bad.isidentifier() or not bad.isascii():  # (a well-formed unknown key is the engine's to refuse)
        write_preset(set_line=f'{toml_text(bad + ".x")} = 1.0'), refused(make_runs(), ("key", bad))
    checked += 1
for window in ('"500; touch x"', "-1.0", "true", "inf"):
    write_preset(extra=f"analysis_window = {window}")
    r = make_runs()
    assert r.returncode != 0 and "analysis_window" in r.stderr, (window, r.stderr)
for bad in ("../../x", "a;b", "-rf"):
    r = subprocess.run([sys.executable, script, "--root", root, "--", bad], capture_output=True, text=True)
    assert r.returncode != 0 and "is not allowed" in r.stderr, (bad, r.stderr)

# [fits.GROUP]: `fitted = false` takes a group that is not a sweep in θ out of the fits (runs.mk's
# PRESET_FITTED, which make's fit rules and the campaign's commit read); anything but a boolean, or an
# unknown key, is refused by name.
def fitted_line():
    with open(os.path.join(root, "data", "runs", "p", "runs.mk")) as f:
        return next(line for line in f if line.startswith("PRESET_FITTED :="))
write_preset(group="scan")
assert make_runs().returncode == 0 and fitted_line().split() == ["PRESET_FITTED", ":=", "scan"]
write_preset(group="scan", extra="[fits.scan]\nfitted = false\nconvective_from = 18.0")
assert make_runs().returncode == 0 and fitted_line().split() == ["PRESET_FITTED", ":="]
for bad in ('fitted = 0', 'fitted = "no"', 'sweep = false'):
    write_preset(group="scan", extra=f"[fits.scan]\n{bad}")
    r = make_runs()
    assert r.returncode != 0 and "[fits.scan]" in r.stderr and bad.split()[0] in r.stderr, (bad, r.stderr)

# A string value is data: each payload goes into the run file as itself.
for value in PAYLOADS:
    write_preset(set_line=f'"initial.file" = {toml_text(value)}')
    r = make_runs()
    assert r.returncode == 0, (value, r.stderr)
    with open(os.path.join(root, "data", "runs", "p", "a21.toml"), "rb") as f:
        assert tomllib.load(f)["initial"]["file"] == value, value

# Make on a copy of the project whose preset holds the payloads where make_runs accepts them (string
# values), and refuses the rest: nothing runs (the canary), nothing is written outside the copy.
copy = tempfile.mkdtemp()
for part in ("Makefile", "pipeline", "data/presets", "paper_figures", "cmake"):
    src = os.path.join(project, part)
    (shutil.copytree if os.path.isdir(src) else shutil.copy)(src, os.path.join(copy, part))
outside_before = set(os.listdir(os.path.dirname(copy)))  # (other programs write there too)
env = dict(os.environ, MAKEFLAGS="")
for value in PAYLOADS:
    with open(os.path.join(copy, "data", "presets", "evil.toml"), "w") as f:
        f.write(f'map_layered = {toml_text("a21")}\n[[run]]\nname = "a21"\n'
                f'set = {{ "geometry.angle_deg" = 21.0, "initial.file" = {toml_text(value)} }}\n')
    for goal in ("runs", "-n figures", "-n simulations"):
        subprocess.run(["make", "-C", copy, "PRESET=evil", "BUILD=" + os.path.join(copy, "build")] + goal.split(),
                       capture_output=True, text=True, env=env, timeout=120)
    for field in ("map_layered", "map_convective"):
        with open(os.path.join(copy, "data", "presets", "evil.toml"), "w") as f:
            f.write(f'{field} = {toml_text(value)}\n[[run]]\nname = "a21"\nset = {{ "geometry.angle_deg" = 21.0 }}\n')
        for goal in ("runs", "-n figures"):
            subprocess.run(["make", "-C", copy, "PRESET=evil", "BUILD=" + os.path.join(copy, "build")] + goal.split(),
                           capture_output=True, text=True, env=env, timeout=120)
    assert not os.path.exists(canary), ("a payload ran", value)
    assert not os.path.exists(os.path.join(copy, "x")), ("x after", value)
for bad in ("../../evil", "../x", "%", "a b", "$(shell touch x)"):
    r = subprocess.run(["make", "-C", copy, "-n", "runs", "PRESET=" + bad], capture_output=True, text=True, env=env)
    assert r.returncode != 0 and "no preset" in r.stderr, (bad, r.stderr)
for written in ("x", "evil", "evil.toml"):
    assert written not in set(os.listdir(os.path.dirname(copy))) - outside_before, written
    assert not os.path.exists(os.path.join(copy, written)), written
assert not os.path.exists(os.path.join(root, "x")) and not os.path.exists("x")
print(f"preset fields: {checked} payloads refused in names, groups, map choices and keys, 4 bad windows, 3 bad fits "
      f"tables and 3 bad preset names refused; {len(PAYLOADS)} payloads kept as string values; make ran none of them")
