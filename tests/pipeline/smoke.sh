#!/usr/bin/env bash
# The whole pipeline end to end on the smoke preset: simulate, analyse, fit, plot, then audit the
# rerun bit for bit and run the published-number check. Run by CTest (make test).
set -euo pipefail
root=$1 build=$2
cd "$root"
rm -rf "$build/runs/smoke" "$build/results/smoke" "$build/figures/smoke" "$build/events-smoke.jsonl" "$build/audit"
make --no-print-directory figures PRESET=smoke BUILD="$build"
for f in kinetic_energy packing_fraction_z packing_fraction_map wall_friction_z pressure_z base_pressure_y velocity_y \
         velocity_z bagnold_collapse temperature_z temperature_y flow_temperature_map inertial_number_z bagnold_ratio mu_i \
         wall_friction_table; do
  for ext in png pdf; do
    test -s "$build/figures/smoke/$f.$ext" || { echo "missing figure $f.$ext"; exit 1; }
  done
done
test -s "$build/figures/smoke/wall_friction_table.md"
events=$(wc -l < "$build/events-smoke.jsonl")
# Nothing is out of date: a second `make figures` runs no step.
make --no-print-directory figures PRESET=smoke BUILD="$build" > /dev/null
test "$(wc -l < "$build/events-smoke.jsonl")" -eq "$events" || { echo "make figures reran up-to-date steps"; exit 1; }
make --no-print-directory audit PRESET=smoke BUILD="$build"
# The checker must report every published quantity; the smoke numbers are not expected to agree.
out=$(make --no-print-directory check-published PRESET=smoke BUILD="$build" 2>&1 || true)
echo "$out"
for q in "θ_min, side walls" "regime at 18°" "μ̂_W at 23°" "μ(I) convective I_0" "θ_min, periodic y" "kinetic energy, bumpy base"; do
  grep -q "$q" <<<"$out" || { echo "check-published did not report '$q'"; exit 1; }
done
