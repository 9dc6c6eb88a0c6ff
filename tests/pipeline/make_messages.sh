#!/usr/bin/env bash
# What `make figures` does with a preset's committed results (pipeline/pipeline.mk), in a scratch copy of
# the tree's top (the Makefile, pipeline/ and the presets linked; data/results its own): with some runs
# committed it stops and points to the campaign; with every run committed it draws from them and
# simulates nothing.
set -euo pipefail
root=$1 build=$2
scratch="$build/test-scratch/make-messages"
rm -rf "$scratch" && mkdir -p "$scratch/data"
ln -s "$root/Makefile" "$root/pipeline" "$root/paper_figures" "$scratch/"
ln -s "$root/data/presets" "$root/data/runs" "$root/data/published.toml" "$scratch/data/"
runs=$(sed 1d "$root/data/runs/smoke/manifest.csv" | cut -d, -f1)
first=$(echo "$runs" | head -1)
mkdir -p "$scratch/data/results/smoke/$first" && touch "$scratch/data/results/smoke/$first/summary.csv"
if out=$(make -C "$scratch" -n figures PRESET=smoke BUILD="$build" 2>&1); then
  echo "make figures went on with 1 run committed:"; echo "$out" | tail -5; exit 1
fi
echo "$out" | grep -q "campaign is under way (1 runs committed in data/results/smoke)" ||
  { echo "make figures did not say the campaign is under way:"; echo "$out" | tail -5; exit 1; }
for r in $runs; do mkdir -p "$scratch/data/results/smoke/$r" && touch "$scratch/data/results/smoke/$r/summary.csv"; done
for g in $(sed 1d "$root/data/runs/smoke/manifest.csv" | cut -d, -f2 | sort -u); do
  mkdir -p "$scratch/data/results/smoke/fits-$g" && touch "$scratch/data/results/smoke/fits-$g/fits.csv"
done
out=$(make -C "$scratch" -n figures PRESET=smoke BUILD="$build" 2>&1) ||
  { echo "make figures failed with every run committed:"; echo "$out" | tail -5; exit 1; }
echo "$out" | grep -q "paper_figures/kinetic_energy.py --results data/results/smoke" ||
  { echo "no figure drawn from the committed results"; echo "$out" | tail -5; exit 1; }
! echo "$out" | grep -q -e "--name simulate:" -e "--name analyse:" -e "--name fit:" ||
  { echo "make figures would simulate, analyse or fit again with every run committed"; exit 1; }
echo "make figures: stops with a pointer to the campaign while runs are missing; draws from the committed runs once all are in"
