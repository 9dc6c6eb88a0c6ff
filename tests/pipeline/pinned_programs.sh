#!/usr/bin/env bash
# PROGRAMS=pinned, what a campaign passes to the steps it runs through Make (pipeline/pipeline.mk): the
# build's programs are taken as they are, never rebuilt from a tree that changed since the campaign
# started; a missing one stops make before anything runs. Without it, a target that needs a program
# builds the programs first.
set -euo pipefail
root=$1
scratch=$(mktemp -d) && trap 'rm -rf "$scratch"' EXIT
fake="$scratch/build"
mkdir -p "$fake/bin"
run=$(sed 1d "$root/data/runs/smoke/manifest.csv" | cut -d, -f1 | head -1)
summary="$fake/results/smoke/$run/summary.csv"
dry() { make -C "$root" --no-print-directory -n PRESET=smoke BUILD="$fake" "$@" "$summary" 2>&1; }

out=$(dry) || true
echo "$out" | grep -q "cmake --build $fake" || { echo "without PROGRAMS=pinned the programs are not built first:"; echo "$out" | head; exit 1; }

for p in flatchute-sim flatchute-analyze flatchute-fit; do printf '#!/bin/sh\n' > "$fake/bin/$p" && chmod +x "$fake/bin/$p"; done
out=$(dry PROGRAMS=pinned) || { echo "make -n PROGRAMS=pinned failed:"; echo "$out" | tail; exit 1; }
! echo "$out" | grep -q "cmake" || { echo "PROGRAMS=pinned would rebuild the programs:"; echo "$out" | grep cmake; exit 1; }
echo "$out" | grep -q -e "--name simulate:$run" || { echo "PROGRAMS=pinned would not simulate $run:"; echo "$out" | head; exit 1; }

rm "$fake/bin/flatchute-sim"
if out=$(make -C "$root" --no-print-directory PRESET=smoke BUILD="$fake" PROGRAMS=pinned "$summary" 2>&1); then
  echo "PROGRAMS=pinned went on without flatchute-sim"; exit 1
fi
echo "$out" | grep -q "flatchute-sim is missing, and PROGRAMS=pinned takes the build as it is" ||
  { echo "no clear error for a missing pinned program:"; echo "$out" | tail -5; exit 1; }
test ! -e "$fake/runs" || { echo "PROGRAMS=pinned without flatchute-sim left a run directory"; exit 1; }
echo "PROGRAMS=pinned: the build's programs as they are, none rebuilt; a missing one stops make first"
