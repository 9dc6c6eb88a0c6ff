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
         wall_friction_table regime_diagram; do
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
# A file edited after the fact is named by make verify (and make audit), which then fail.
make --no-print-directory verify PRESET=smoke BUILD="$build"
summary="$build/results/smoke/a15/summary.csv"
cp "$summary" "$build/summary.saved"
sed -i 's/^kinetic_energy,[^,]*/kinetic_energy,1234/' "$summary"
if out=$(make --no-print-directory verify PRESET=smoke BUILD="$build" 2>&1); then echo "make verify passed an edited table"; exit 1; fi
grep -q "a15/summary.csv differs" <<<"$out" || { echo "make verify did not name the edited table: $out"; exit 1; }
mv "$build/summary.saved" "$summary"
# The provenance as an RO-Crate 1.1, validated against the specification's requirements and the files.
# A second crate leaves the first out (it describes the log, it is not one of its products) and validates.
make --no-print-directory crate PRESET=smoke BUILD="$build"
make --no-print-directory crate PRESET=smoke BUILD="$build"
test "$(grep -c '"step": "crate:smoke"' "$build/events-smoke.jsonl")" -eq 2 || { echo "make crate is not a logged step"; exit 1; }
# The checker must report every published quantity; the smoke numbers are not expected to agree.
out=$(make --no-print-directory check-published PRESET=smoke BUILD="$build" 2>&1 || true)
echo "$out"
md="$build/results/smoke/check-published.md"
for q in "θ_min, side walls" "regime at 18°" "μ̂_W at 23°" "μ(I) convective I_0" "θ_min, periodic y" "kinetic energy, bumpy base"; do
  grep -q "$q" <<<"$out" || { echo "check-published did not report '$q'"; exit 1; }
  grep -q "^| $q" "$md" || { echo "$md has no row '$q'"; exit 1; }
done
# The table names the results from the repository's root, whatever path make was given (a committed
# table must not depend on where the checkout is).
case "$(cd "$build" && pwd)/" in "$(pwd)/"*)
  grep -q "^# The paper's numbers against ours (${build#"$(pwd)/"}/results/smoke)" "$md" ||
    { echo "$md does not name its results from the repository's root: $(head -1 "$md")"; exit 1; } ;;
esac
# Every FAIL of the Markdown table has its explanation, or says it has none yet.
# (A FAIL measured on a window its run flagged as not steady reads "FAIL (not steady)".)
fails=$(grep -cE '\| \*\*FAIL( \(not steady\))?\*\* \|' "$md" || true)
explained=$(grep -E '\| \*\*FAIL( \(not steady\))?\*\* \|' "$md" | grep -vc '| no explanation yet |$' || true)
printed=$(grep -cE '  FAIL( \(not steady\))? *$' <<<"$out" || true)
test "$fails" -eq "$printed" || { echo "$md ($fails) and the printed table ($printed) disagree on the FAILs"; exit 1; }
test "$explained" -eq 0 || { echo "the smoke preset has no explanations, yet $md explains a FAIL"; exit 1; }
# A run whose marker is deleted is simulated again, and what follows from it is redone; no other run.
run=$(sed -n 's/^PRESET_RUNS := \([^ ]*\).*/\1/p' data/runs/smoke/runs.mk)
rm "$build/runs/smoke/$run.done"
lines=$(wc -l < "$build/events-smoke.jsonl")
make --no-print-directory figures PRESET=smoke BUILD="$build" > /dev/null
test -e "$build/runs/smoke/$run.done" || { echo "the run $run was not simulated again"; exit 1; }
new_steps=$(tail -n +"$((lines + 1))" "$build/events-smoke.jsonl" | sed -n 's/^{"step": "\([a-z]*:[^"]*\)".*/\1/p' | sort | tr '\n' ' ')
echo "steps redone after deleting $run.done: $new_steps"
grep -q "simulate:$run " <<<"$new_steps" || { echo "simulate:$run was not redone"; exit 1; }
grep -q "analyse:$run " <<<"$new_steps" || { echo "analyse:$run was not redone"; exit 1; }
test "$(grep -o 'simulate:' <<<"$new_steps" | wc -l)" -eq 1 || { echo "other runs were simulated again"; exit 1; }
