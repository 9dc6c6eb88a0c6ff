#!/usr/bin/python3
"""The build's instruction set does not change a result (issue 40, docs/reproducibility.md): the engine
built for baseline x86-64 (no AVX: FLATCHUTE_AVX2 and FLATCHUTE_AVX512 off) and the default build (AVX-512
or AVX2 where the building machine has them) run the same short run, a bumpy channel with contacts,
walls and online averages, on 2 threads; every dataset of every snapshot, of the checkpoint and of the
averages, and every row of the series, are the same bytes. (The files' provenance differs: it records
the build flags.) Run by CTest: isa_check.py SOURCE_DIR BUILD_DIR."""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

source, build = (os.path.abspath(p) for p in sys.argv[1:3])
baseline = os.path.join(build, "isa-baseline")
subprocess.run(["cmake", "-S", source, "-B", baseline, "-DCMAKE_BUILD_TYPE=Release", "-DFLATCHUTE_AVX2=OFF",
                "-DFLATCHUTE_AVX512=OFF"], check=True, capture_output=True)
subprocess.run(["cmake", "--build", baseline, "-j", "2", "--target", "flatchute-sim"], check=True, capture_output=True)
flags = {}
work = os.path.join(build, "test-scratch", "isa")
shutil.rmtree(work, ignore_errors=True)
for name, binaries in (("default", build), ("baseline", baseline)):
    sim = os.path.join(binaries, "bin", "flatchute-sim")
    flags[name] = next(l for l in subprocess.run([sim, "--version"], capture_output=True, text=True).stdout.splitlines()
                       if l.startswith("build_flags"))
    subprocess.run([sim, "--set", "geometry.length=8", "--set", "geometry.width=8", "--set", 'geometry.base="bumpy"',
                    "--set", "run.duration=1.5", "--set", "output.snapshot_every=0.5", "--set", "output.checkpoint_every=0.5",
                    "--set", "initial.drop_height=0.8", "--set", "averaging.sample_every=0.1", "--set", "averaging.block=0.5",
                    "--set", "averaging.window=1.5", "--set", "averaging.start=0", "--threads", "2", "--quiet",
                    "--out", os.path.join(work, name)], check=True)
assert "avx" not in flags["baseline"], flags["baseline"]


def datasets(path):
    found = {}
    with h5py.File(path) as f:
        f.visititems(lambda key, item: found.__setitem__(key, item[()]) if isinstance(item, h5py.Dataset) else None)
    return found


compared = 0
a, b = os.path.join(work, "default"), os.path.join(work, "baseline")
for base, _, files in os.walk(a):
    for file in files:
        relative = os.path.relpath(os.path.join(base, file), a)
        if file.endswith(".h5"):
            x, y = datasets(os.path.join(a, relative)), datasets(os.path.join(b, relative))
            assert x.keys() == y.keys(), relative
            for key in x:
                assert np.asarray(x[key]).tobytes() == np.asarray(y[key]).tobytes(), (relative, key)
                compared += 1
        elif file == "series.csv":
            rows = [[l for l in open(os.path.join(d, relative)) if l[:1].isdigit()] for d in (a, b)]
            assert rows[0] == rows[1] and rows[0], "series rows differ"
print(f"ISA: {compared} datasets and every series row the same bytes from the default build ({flags['default']}) "
      f"and the baseline x86-64 build ({flags['baseline']})")
