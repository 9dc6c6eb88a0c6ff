#!/usr/bin/python3
"""make figures-so-far PRESET=paper: the paper's figures from the runs a campaign has committed so far.

While a campaign is under way, `make figures` waits for every run. This draws every figure from the
runs committed in data/results/PRESET/ now: each group's fits from its runs so far (a branch with too
few runs for its fit is left out of the fit's figure, as flatchute-fit reports), the example maps from
the preset's example runs when they are done. The PNGs go to data/results/PRESET/figures/ with a
README.md that names the runs drawn; `make campaign-commit`, once every run is done, draws them again
from all of them (same place).

    figures_so_far.py --preset paper --build build --work build
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import tomllib

from pipeline import ROOT
from pipeline.results import records

PY = "/usr/bin/python3"


def stage(done, manifest, committed, scratch):
    """A results folder of the committed runs done (links) and their manifest, as `make figures` reads them."""
    shutil.rmtree(scratch, ignore_errors=True)
    results = os.path.join(scratch, "results")
    os.makedirs(results), os.makedirs(os.path.join(scratch, "figures"))
    for r in done:
        os.symlink(os.path.join(committed, r["name"]), os.path.join(results, r["name"]))
    with open(os.path.join(scratch, "manifest.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(manifest[0]))
        w.writeheader(), w.writerows(done)
    return results


def fit_options(preset_name):
    """group -> flatchute-fit's options, as `make` passes them (PRESET_FIT_GROUP of the preset's runs.mk)."""
    options = {}
    with open(os.path.join(ROOT, "data", "runs", preset_name, "runs.mk")) as f:
        for line in f:
            name, _, value = line.partition(" := ")
            if name.startswith("PRESET_FIT_"):
                options[name[len("PRESET_FIT_"):]] = value.split()
    return options


def fit_groups(preset_name, build, results, done):
    fit = os.path.join(os.path.abspath(build), "bin", "flatchute-fit")
    options = fit_options(preset_name)
    for group in sorted({r["group"] for r in done}):
        dirs = [os.path.join(results, r["name"]) for r in done if r["group"] == group]
        subprocess.run([fit, *dirs, *options.get(group, []), "--out", os.path.join(results, f"fits-{group}")], check=True,
                       stdout=subprocess.DEVNULL)


def draw(preset_name, scratch, done):
    """Every paper figure into SCRATCH/figures; the (name, last error line) of those that could not be drawn."""
    with open(os.path.join(ROOT, "data", "presets", f"{preset_name}.toml"), "rb") as f:
        preset = tomllib.load(f)
    names = {r["name"] for r in done}
    examples = {k: preset.get(f"map_{k}", "") if preset.get(f"map_{k}", "") in names else "" for k in ("layered", "convective")}
    failed = []
    for script in sorted(p for p in os.listdir(os.path.join(ROOT, "paper_figures")) if p.endswith(".py") and p != "common.py"):
        name = script[:-3]
        p = subprocess.run([PY, os.path.join(ROOT, "paper_figures", script), "--results", os.path.join(scratch, "results"),
                            "--manifest", os.path.join(scratch, "manifest.csv"), "--layered", examples["layered"],
                            "--convective", examples["convective"], "--out", os.path.join(scratch, "figures", name)],
                           capture_output=True, text=True, env=dict(os.environ, SOURCE_DATE_EPOCH="0"))
        if p.returncode != 0:
            failed.append((name, (p.stderr.strip().splitlines() or ["?"])[-1]))
    return failed


def publish(preset_name, drawn, target, done, manifest, failed):
    """The PNGs into TARGET with a README.md naming the runs drawn and the figures not drawn yet."""
    os.makedirs(target, exist_ok=True)
    pngs = sorted(f for f in os.listdir(drawn) if f.endswith(".png"))
    for png in pngs:
        shutil.copy(os.path.join(drawn, png), os.path.join(target, png))
    with open(os.path.join(target, "README.md"), "w") as f:
        f.write(f"# The {preset_name} preset's figures, drawn from the runs done so far\n\n"
                f"{len(done)} of {len(manifest)} runs ({', '.join(r['name'] for r in done)}), drawn "
                f"by `make figures-so-far PRESET={preset_name}`; each group's fits "
                "from its runs so far. `make campaign-commit` draws them again from every run once all are done.\n")
        if failed:
            f.write("\nNot drawn yet (the runs they need are not done):\n\n")
            for name, why in failed:
                f.write(f"- `{name}`: {why}\n")
    return pngs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", required=True)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--work", help="scratch (default: --build)")
    ap.add_argument("--data", default=os.path.join(ROOT, "data"), help="where the results are committed")
    args = ap.parse_args()
    committed = os.path.join(args.data, "results", args.preset)
    manifest = records(os.path.join(ROOT, "data", "runs", args.preset, "manifest.csv"))
    done = [r for r in manifest if os.path.exists(os.path.join(committed, r["name"], "summary.csv"))]
    if not done:
        sys.exit(f"error: no run of the {args.preset} preset is committed in {committed} yet")
    scratch = os.path.join(os.path.abspath(args.work or args.build), "figures-so-far", args.preset)
    fit_groups(args.preset, args.build, stage(done, manifest, committed, scratch), done)
    failed = draw(args.preset, scratch, done)
    pngs = publish(args.preset, os.path.join(scratch, "figures"), os.path.join(committed, "figures"), done, manifest, failed)
    print(f"{len(pngs)} figures from {len(done)} of {len(manifest)} runs in {committed}/figures"
          + (f"; not drawn: {', '.join(n for n, _ in failed)}" if failed else ""))


if __name__ == "__main__":
    main()
