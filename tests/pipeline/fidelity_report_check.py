#!/usr/bin/python3
"""The fidelity report (pipeline/comparison/report.py, `compare_lammps.py report`) from series made up
for the test, whose window means and partings are known by hand: the table's cells, the signed
parting, a run still going, and the figure. Run by CTest."""
import os
import shutil
import sys
import tempfile

from pipeline.comparison.runner import window_mean
from pipeline.comparison.report import write_report


def run(name, model, code="flatchute", duration=500):
    return {"name": name, "angle": 16, "state": "settled-s1", "model": model, "duration": duration, "code": code}


# time, kinetic energy (mgD), mean v_x (sqrt(gD)): KE = t for the default, 1.1 t for the variant, which
# stops at t = 300 (a run still going); LAMMPS has none yet.
SERIES = {"ours": [(t, float(t), 2.0) for t in range(501)],
          "variant": [(t, 1.1 * t, 3.0) for t in range(301)]}
RUNS = [run("ours", "flatchute"), run("variant", "lammps"), run("code", "lammps", code="lammps")]


def expect(text, line, what):
    if line not in text:
        sys.exit(f"fidelity report: {what}: no line with\n  {line}\nin\n{text}")


def main():
    out = tempfile.mkdtemp()
    try:
        write_report(RUNS, lambda name: SERIES.get(name), window_mean, out)
        table = open(os.path.join(out, "table.md")).read()
        # Over [0, 20] the mean of t is 10; over [450, 500], 475.
        expect(table, "| 16°, pack s1 | flatchute default | 500 | 10, 2 | 35, 2 | 100, 2 | 200, 2 | 300, 2 | 400, 2 | 475, 2 |",
               "the default's window means")
        expect(table, "| 16°, pack s1 | flatchute, LAMMPS's readings | 300 (running) | 11, 3 |", "the variant, still going")
        if "LAMMPS 20220106" in table:
            sys.exit("fidelity report: a run without a series is in the table")
        parting = open(os.path.join(out, "parting.md")).read()
        # (t − 1.1 t) / 1.1 t = −0.0909 at every t the two share; t = 50 is one of them.
        expect(parting, "| 16°, pack s1 | flatchute default against flatchute, LAMMPS's readings | -9.1e-02 |",
               "the signed parting")
        if os.path.getsize(os.path.join(out, "vx_t.png")) < 10000:
            sys.exit("fidelity report: the figure is (nearly) empty")
        print("fidelity report: window means, a run still going, the signed parting and the figure as computed by hand")
    finally:
        shutil.rmtree(out)


if __name__ == "__main__":
    main()
