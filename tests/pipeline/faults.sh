#!/usr/bin/env bash
# Faults and inputs the engine cannot simulate end in a message and a non-zero exit, never a signal
# (issue 41, docs/reliability.md): a full disk during a checkpoint (RLIMIT_FSIZE, the same failed
# write) leaves the last good checkpoint, from which --resume gives the bytes of a run that never
# failed; a 2 GB sparse or a binary grain file is refused within seconds in bounded memory; an unknown
# option is exit 2 for every program. Run by CTest.
set -euo pipefail
build=$1
sim="$build/bin/flatchute-sim"
work="$build/test-scratch/faults"
rm -rf "$work" && mkdir -p "$work"
args=(--set geometry.length=10 --set geometry.width=10 --set run.duration=20 --set output.snapshot_every=2
      --set output.checkpoint_every=2 --threads 1 --quiet)
"$sim" "${args[@]}" --out "$work/straight"

# A write that fails (files limited to 100 kB: the checkpoint outgrows it at t = 4).
status=0
(ulimit -f 100; trap '' XFSZ; exec "$sim" "${args[@]}" --out "$work/full") 2> "$work/full.err" || status=$?
test "$status" -eq 1 || { echo "a failed write exited $status, expected 1:"; cat "$work/full.err"; exit 1; }
grep -q "cannot write '.*checkpoint.h5.tmp' (File too large): '.*checkpoint.h5' is left as it was" "$work/full.err" ||
  { echo "no message naming the file:"; cat "$work/full.err"; exit 1; }
test -e "$work/full/checkpoint.h5" -a ! -e "$work/full/checkpoint.h5.tmp" ||
  { echo "the last good checkpoint is not there, or the partial one is left"; ls -la "$work/full"; exit 1; }
"$sim" "${args[@]}" --out "$work/full" --resume
diff -r "$work/straight" "$work/full" > /dev/null || { echo "the run resumed after the failed write differs"; exit 1; }
echo "a failed write: exit 1, the file named, the last good checkpoint kept, the resumed run the same bytes"

# Grain files that are not grain files: refused at their first line, in bounded memory (1 GB of address space).
truncate -s 2G "$work/sparse.csv"
head -c 100000 "$sim" > "$work/binary.csv"  # a program given by mistake (ELF: byte 0x7f first)
for file in sparse binary; do
  status=0
  start=$(date +%s.%N)
  (ulimit -v 1000000; exec timeout 10 "$sim" "${args[@]}" --set initial.kind=file --set "initial.file=$work/$file.csv" \
    --out "$work/$file") 2> "$work/$file.err" || status=$?
  seconds=$(echo "$(date +%s.%N) - $start" | bc)
  test "$status" -eq 2 || { echo "a $file grain file exited $status, expected 2:"; cat "$work/$file.err"; exit 1; }
  grep -qE "a control character|a line longer than" "$work/$file.err" || { echo "a $file grain file: wrong message:"; cat "$work/$file.err"; exit 1; }
  test ! -e "$work/$file" || { echo "a refused grain file left a run directory"; exit 1; }
  echo "a $file grain file refused in $seconds s: $(cat "$work/$file.err")"
done
rm -f "$work/sparse.csv"

# Inputs the engine cannot simulate: each a message and exit 2, nothing written.
printf 'diameter,x,y,z,vx\n1,5,5,3,1e300\n' > "$work/fast.csv"
printf 'id,diameter,x,y,z\n1.5,1,5,5,3\n' > "$work/half_id.csv"
printf 'diameter,x,y,z\n0.05,5,5,3\n' > "$work/tiny.csv"
n=0
for case in "grains.mass_holdup=0.001" "grains.mass_holdup=1e5" "grains.mass_holdup=1e9" "run.duration=1e15" \
            "initial.file=$work/fast.csv" "initial.file=$work/half_id.csv" "initial.file=$work/tiny.csv" "initial.file=$work"; do
  status=0
  extra=(--set "$case")
  [[ $case == initial.file=* ]] && extra+=(--set initial.kind=file)
  (ulimit -v 4000000; exec timeout 20 "$sim" "${args[@]}" "${extra[@]}" --out "$work/bad") 2> "$work/bad.err" || status=$?
  test "$status" -eq 2 || { echo "$case: exit $status, expected 2 (a message, not a signal):"; cat "$work/bad.err"; exit 1; }
  grep -q "^error: " "$work/bad.err" || { echo "$case: no error message"; exit 1; }
  test ! -e "$work/bad" || { echo "$case: a run directory was written"; exit 1; }
  n=$((n + 1))
done
echo "$n inputs the engine cannot simulate: each refused with a message and exit 2, nothing written"

# A bad command line is exit 2 for every program (CLI11's own code for an unknown option was 109).
for program in flatchute-sim flatchute-export flatchute-analyze flatchute-fit; do
  status=0
  "$build/bin/$program" --no-such-option > /dev/null 2>&1 || status=$?
  test "$status" -eq 2 || { echo "$program --no-such-option: exit $status, expected 2"; exit 1; }
  "$build/bin/$program" --help | grep -q "Exit status" || { echo "$program --help names no exit status"; exit 1; }
done
echo "an unknown option: exit 2 for the four programs, each --help naming its exit statuses"
