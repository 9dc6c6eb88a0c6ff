#!/usr/bin/env bash
# What a campaign commits, and a campaign continued on another machine from what was committed: the
# smoke preset stopped by its deadline part-way, its progress committed (checkpoints, series, averages)
# into a scratch data folder, resumed from there in a fresh work folder to the end, and committed again:
# results, single-precision averages, fits, figures and the published-number check. The runs resumed
# from committed progress must be the same bytes as the runs of a campaign that never stopped.
set -euo pipefail
root=$1 build=$2
cd "$root"
work="$build/test-scratch/campaign-commit"
rm -rf "$work" && mkdir -p "$work"
campaign() { /usr/bin/python3 -m pipeline.campaign "$1" --preset smoke --build "$build" "${@:2}"; }
runs=$(sed 1d data/runs/smoke/manifest.csv | cut -d, -f1)

# The reference: the whole preset in one go.
campaign run --work "$work/straight" --data "$work/unused" --hours 1 > "$work/straight.log"

# Segments of 1.5 of the runs' 3.5 time units: every run stops part-way; its progress goes into the data folder.
campaign run --work "$work/first" --data "$work/data" --hours 1 --segment-time 1.5 > "$work/first.log"
campaign commit --work "$work/first" --data "$work/data" > "$work/first-commit.log"
test -z "$(ls -d "$work"/data/results/smoke/fits-* 2>/dev/null)" || { echo "fits committed before their group's runs were done"; exit 1; }
progress=$(ls "$work/data/campaign/smoke" 2>/dev/null | wc -l)
test "$progress" -gt 0 || { echo "no run's progress was committed"; cat "$work/first.log" "$work/first-commit.log"; exit 1; }
for d in "$work"/data/campaign/smoke/*/; do
  for f in checkpoint.h5 series.csv config.toml; do
    test -s "$d/$f" || { echo "committed progress $d lacks $f"; exit 1; }
  done
done

# Another machine: a fresh work folder, the same data folder; the campaign restores and finishes.
campaign run --work "$work/second" --data "$work/data" --hours 1 > "$work/second.log"
grep -q ": resumed from .*campaign/smoke/" "$work/second.log" || { echo "nothing was resumed"; cat "$work/second.log"; exit 1; }
campaign commit --work "$work/second" --data "$work/data" > "$work/second-commit.log"
test -z "$(ls "$work/data/campaign/smoke" 2>/dev/null)" || { echo "finished runs' progress was not removed"; exit 1; }
for run in $runs; do
  # A resumed run appends a comment line to its series; its rows and every other file are the same bytes.
  for f in checkpoint.h5 averages.h5 config.toml finished.txt; do
    cmp "$work/straight/runs/smoke/$run/$f" "$work/second/runs/smoke/$run/$f" ||
      { echo "$run/$f differs between the straight campaign and the resumed one"; exit 1; }
  done
  diff <(grep -v '^#' "$work/straight/runs/smoke/$run/series.csv") <(grep -v '^#' "$work/second/runs/smoke/$run/series.csv") ||
    { echo "$run/series.csv rows differ after a resume from committed progress"; exit 1; }
  committed="$work/data/results/smoke/$run"
  for f in summary.csv profile_z.csv map_yz.csv averages.h5 series.csv config.toml finished.txt events.jsonl cost.csv; do
    test -s "$committed/$f" || { echo "$committed lacks $f"; exit 1; }
  done
  # Its cost: both segments' wall time (run on two "machines"), and grains × steps.
  # (At least the two segments; a segment stopped to resume on the core another run freed is two.)
  test "$(grep -c '"step": "simulate:' "$committed/events.jsonl")" -ge 2 || { echo "$run: not both segments in its events"; exit 1; }
  # (One or two threads a segment, as the cores came free: core-seconds between 1 and 2 times the seconds;
  # the CPU seconds the segments used logged for each, at most their core-seconds, a second for rounding.)
  awk -F, 'NR == 3 && !($4 > 0 && $5 >= 0 && $4 == $1 * $2 && $7 >= $5 && $7 <= 2 * $5 && $8 ~ /^[0-9]+$/ && $8 <= $7 + 1) { exit 1 }' "$committed/cost.csv" ||
    { echo "$run: cost.csv is wrong"; cat "$committed/cost.csv"; exit 1; }
done
# The committed averages: single precision, readable by the analysis to the same labels.
/usr/bin/python3 - "$work/data/results/smoke" <<'PY'
import glob, sys
import h5py, numpy as np
for path in glob.glob(sys.argv[1] + "/*/averages.h5"):
    with h5py.File(path) as f:
        assert "committed_copy" in f.attrs, path
        grids = []
        f.visititems(lambda n, o: grids.append(o.dtype) if isinstance(o, h5py.Dataset) and o.ndim == 2 and o.size > 1000 else None)
        assert grids and all(d == np.float32 for d in grids), (path, set(grids))
PY
run=$(echo "$runs" | head -1)
"$build/bin/flatchute-analyze" "$work/data/results/smoke/$run" --out "$work/reanalysed" --source averages > /dev/null
grep '^regime,' "$work/reanalysed/summary.csv" | cut -d, -f5 > "$work/label.again"
grep '^regime,' "$work/data/results/smoke/$run/summary.csv" | cut -d, -f5 | cmp - "$work/label.again" ||
  { echo "the committed single-precision averages give another label"; exit 1; }
# The figures from the runs committed so far, into the data folder, naming the runs drawn.
/usr/bin/python3 -m pipeline.report.figures_so_far --preset smoke --build "$build" --work "$work/so-far" --data "$work/data" > "$work/so-far.log"
test "$(ls "$work"/data/results/smoke/figures/*.png | wc -l)" -ge 16 || { echo "figures-so-far drew too few"; cat "$work/so-far.log"; exit 1; }
grep -q "6 of 6 runs (a8, a15" "$work/data/results/smoke/figures/README.md" || { echo "figures/README.md does not name the runs"; exit 1; }
# Once every run is done: fits, figures and the check, drawn from the committed results.
test -s "$work/data/results/smoke/fits-main/fits.csv" || { echo "no fits committed"; exit 1; }
figures=$(ls "$work"/data/results/smoke/figures/*.png | wc -l)
test "$figures" -ge 16 || { echo "only $figures figures committed"; exit 1; }
grep -q '^| θ_min, side walls' "$work/data/results/smoke/check-published.md" || { echo "no check-published.md"; exit 1; }
# Every committed file a reader takes is logged (commits.jsonl: the commit's own transformations), and so
# are the figures and the check table the commit made.
/usr/bin/python3 -m pipeline.provenance.committed verify "$work/data/results/smoke" ||
  { echo "committed files the logs do not explain"; exit 1; }
for step in commit:figures commit:check-published commit:fits-main; do
  grep -q "\"step\": \"$step\"" "$work/data/results/smoke/commits.jsonl" || { echo "commits.jsonl has no $step"; exit 1; }
done
# A second commit draws the figures again from every run, and its README says so in place of figures-so-far's.
campaign commit --work "$work/second" --data "$work/data" > "$work/third-commit.log"
grep -q "^From all 6 runs" "$work/data/results/smoke/figures/README.md" ||
  { echo "figures/README.md still names the runs so far"; cat "$work/data/results/smoke/figures/README.md"; exit 1; }
# A run left alone gets every slot as threads, to the same bytes.
lone=$(echo "$runs" | head -1)
rm -rf "$work/straight/runs/smoke/$lone" "$work/straight/runs/smoke/$lone.done"
campaign run --work "$work/straight" --data "$work/unused" --hours 1 --jobs 2 > "$work/lone.log"
grep -q "start $lone at t = 0 on 2 threads" "$work/lone.log" || { echo "the lone run did not get 2 threads"; cat "$work/lone.log"; exit 1; }
grep -q -- "--threads 2" "$work/straight/runs/smoke/$lone.log" || { echo "the simulation was not given 2 threads"; exit 1; }
cmp "$work/straight/runs/smoke/$lone/checkpoint.h5" "$work/second/runs/smoke/$lone/checkpoint.h5" ||
  { echo "$lone on 2 threads differs from its 1-thread run"; exit 1; }

# A group's fits as soon as its runs are in, from the committed results alone (a fresh work folder: nothing
# is simulated again): the main and periodic-y groups complete, the bumpy group's one run not committed.
cp -r "$work/data" "$work/part" && rm -rf "$work/part/results/smoke/bumpy_a23" "$work"/part/results/smoke/fits-*
campaign commit --work "$work/fresh" --data "$work/part" > "$work/part-commit.log"
for g in main periodic_y; do
  cmp "$work/data/results/smoke/fits-$g/fits.csv" "$work/part/results/smoke/fits-$g/fits.csv" ||
    { echo "fits-$g of the complete group differ from the campaign's"; cat "$work/part-commit.log"; exit 1; }
done
test ! -e "$work/part/results/smoke/fits-bumpy" || { echo "fits-bumpy committed without its run"; exit 1; }
test -z "$(ls "$work/fresh/runs/smoke" 2>/dev/null)" || { echo "the fits simulated again"; exit 1; }
# A committed run simulated again from t = 0 (--rerun), in the work folder whose log holds its first
# segments, stopped part-way and committed as progress, then finished from there in a fresh work folder
# without --rerun (the mark goes with the progress): committed in place of the old run whole, with the
# rerun's events only, the same bytes.
rerun=$(echo "$runs" | tail -1)
campaign run --work "$work/second" --data "$work/data" --hours 1 --segment-time 1.5 --rerun "$rerun" > "$work/rerun.log"
grep -q "^$rerun: committed, simulated again from t = 0" "$work/rerun.log" && grep -q "start $rerun at t = 0" "$work/rerun.log" ||
  { echo "--rerun did not simulate $rerun again from t = 0"; cat "$work/rerun.log"; exit 1; }
campaign commit --work "$work/second" --data "$work/data" > "$work/rerun-commit.log"
test -s "$work/data/campaign/smoke/$rerun/rerun.txt" || { echo "the rerun's progress does not carry its mark"; exit 1; }
campaign run --work "$work/fourth" --data "$work/data" --hours 1 > "$work/rerun-end.log"
grep -q "^$rerun: resumed from" "$work/rerun-end.log" || { echo "the rerun was not resumed elsewhere"; cat "$work/rerun-end.log"; exit 1; }
campaign commit --work "$work/fourth" --data "$work/data" > "$work/rerun-commit2.log"
/usr/bin/python3 - "$work/data/results/smoke/$rerun/events.jsonl" "$work/fourth/runs/smoke/$rerun/rerun.txt" <<'PY'
import datetime, json, sys
since = datetime.datetime.fromisoformat(open(sys.argv[2]).readline().strip())
events = [json.loads(l) for l in open(sys.argv[1])]
steps = [e["step"].split(":")[0] for e in events]
assert steps.count("simulate") == 2 and "analyse" in steps, f"the rerun's commit holds {steps}"
assert all(datetime.datetime.fromisoformat(e["start"]) >= since for e in events), "an event of the old run was kept"
PY
cmp "$work/straight/runs/smoke/$rerun/checkpoint.h5" "$work/fourth/runs/smoke/$rerun/checkpoint.h5" ||
  { echo "the rerun of $rerun differs from its first run"; exit 1; }
diff <(grep -v '^#' "$work/straight/runs/smoke/$rerun/series.csv") <(grep -v '^#' "$work/data/results/smoke/$rerun/series.csv") ||
  { echo "the committed rerun's series rows differ from the first run's"; exit 1; }
test -z "$(ls "$work/data/campaign/smoke" 2>/dev/null)" || { echo "the finished rerun's progress was not removed"; exit 1; }
/usr/bin/python3 -m pipeline.provenance.committed verify "$work/data/results/smoke" ||
  { echo "the rerun's committed files are not the ones its log names"; exit 1; }
# Once done, a rerun is not started over; a name that is not a committed run of the preset is refused.
campaign run --work "$work/fourth" --data "$work/data" --hours 1 --rerun "$rerun" > "$work/rerun-again.log"
! grep -q "start $rerun" "$work/rerun-again.log" || { echo "the rerun started over"; exit 1; }
if campaign run --work "$work/second" --data "$work/data" --hours 1 --rerun nonesuch > /dev/null 2> "$work/rerun-bad.log"; then
  echo "--rerun of a run the preset does not have was accepted"; exit 1
fi
grep -q "has no run nonesuch" "$work/rerun-bad.log" || { echo "--rerun nonesuch: no clear error"; cat "$work/rerun-bad.log"; exit 1; }
echo "campaign commit: $progress runs stopped part-way and resumed from committed progress to the same bytes; results, single-precision averages, fits (each group's once its runs are in), $figures figures and the check committed; a committed run run again (--rerun) and committed in its place with its own events"
