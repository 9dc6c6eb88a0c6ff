#!/usr/bin/env bash
# flatchute-sim on SIGTERM: finishes its stretch of steps, checkpoints, exits 0 with a message; --resume
# then gives the bytes of a run that never stopped. Run by CTest.
set -euo pipefail
build=$1
sim="$build/bin/flatchute-sim"
work="$build/test-scratch/signals"
rm -rf "$work" && mkdir -p "$work"
args=(--set geometry.length=6 --set geometry.width=8 --set geometry.angle_deg=21 --set run.duration=15
      --set output.snapshot_every=0.5 --set output.checkpoint_every=1 --set output.series_every=0.05
      --set initial.drop_height=0.8 --threads 1)
"$sim" "${args[@]}" --out "$work/straight" --quiet
# SIGTERM to the background job PID after SECONDS; its exit status in $status.
term_after() {
  sleep "$1"
  kill -TERM "$2"
  status=0
  wait "$2" || status=$?
}
"$sim" "${args[@]}" --out "$work/stopped" --profile 2> "$work/stderr" &
term_after 0.6 $!
test "$status" -eq 0 || { echo "exit status $status on SIGTERM, expected 0"; exit 1; }
grep -q "stopped on request at step" "$work/stderr" || { echo "no message on SIGTERM:"; cat "$work/stderr"; exit 1; }
grep -q "^profile: " "$work/stderr" || { echo "--profile printed no time split on SIGTERM:"; cat "$work/stderr"; exit 1; }
test ! -e "$work/stopped/finished.txt" || { echo "the run finished before the signal: make it longer"; exit 1; }
"$sim" "${args[@]}" --out "$work/stopped" --resume --quiet
diff -r "$work/straight" "$work/stopped" > /dev/null || { echo "the resumed run differs from the straight one"; exit 1; }
echo "SIGTERM: checkpoint, exit 0, the time split of --profile, and the resumed run is the same bytes"
# SIGHUP (the terminal or ssh session closed) is a stop as well, not a kill.
"$sim" "${args[@]}" --out "$work/hung_up" 2> "$work/hup_stderr" &
pid=$!
sleep 0.6
kill -HUP "$pid"
status=0
wait "$pid" || status=$?
test "$status" -eq 0 || { echo "exit status $status on SIGHUP, expected 0"; exit 1; }
grep -q "stopped on request at step" "$work/hup_stderr" || { echo "no checkpointed stop on SIGHUP:"; cat "$work/hup_stderr"; exit 1; }
test ! -e "$work/hung_up/finished.txt" || { echo "the run finished before SIGHUP: make it longer"; exit 1; }
"$sim" "${args[@]}" --out "$work/hung_up" --resume --quiet
diff -r "$work/straight" "$work/hung_up" > /dev/null || { echo "the run resumed after SIGHUP differs from the straight one"; exit 1; }
echo "SIGHUP: checkpoint, exit 0, and the resumed run is the same bytes"
# A stop asked while the step is still starting (pipeline/provenance/step.py launching the simulation, which loads)
# is held until the simulation can checkpoint: never a kill.
rm -rf "$work/early"
/usr/bin/python3 -m pipeline.provenance.step --log "$work/events.jsonl" --binaries "$build/bin" --name simulate:early \
  --out-dir "$work/early" --keep-on-failure --done-file "$work/early/finished.txt" -- \
  "$sim" "${args[@]}" --out "$work/early" --quiet > "$work/early.out" &
# Once step.py has begun (it prints the command before starting it): before its first line the
# interpreter itself is still starting, which on a loaded machine takes longer than any fixed delay.
step=$!
for _ in $(seq 200); do grep -q '^\[simulate:early\]' "$work/early.out" 2> /dev/null && break; sleep 0.05; done
term_after 0 $step
test "$status" -eq 75 || { echo "a stop while starting: exit status $status, expected 75 (stopped, resumable)"; exit 1; }
"$sim" "${args[@]}" --out "$work/early" --resume --quiet
diff -r "$work/straight" "$work/early" > /dev/null || { echo "the run stopped while starting resumes to other bytes"; exit 1; }
echo "SIGTERM while starting: held until the checkpoint, and the resumed run is the same bytes"
# The audit, stopped while it builds the code afresh, stops at once and takes its build down with it.
root="$(cd "$(dirname "$0")/../.." && pwd)"
rm -rf "$work/audit" && mkdir -p "$work/audit"
echo '{"id": 1, "step": "noop", "status": "ok", "command": ["true"], "outputs": {}}' > "$work/audit/events.jsonl"
(cd "$root" && exec /usr/bin/python3 -m pipeline.provenance.audit --log "$work/audit/events.jsonl" --build "$work/audit" \
  > "$work/audit/out" 2>&1) &
audit=$!
for _ in $(seq 50); do pgrep -f "$work/audit/audit-build" > /dev/null && break; sleep 0.1; done
pgrep -f "$work/audit/audit-build" > /dev/null || { echo "the audit never started its build:"; cat "$work/audit/out"; exit 1; }
term_after 0 $audit
test "$status" -ne 0 || { echo "a stopped audit exited 0"; exit 1; }
grep -q "audit stopped by SIGTERM" "$work/audit/out" || { echo "no message from the stopped audit:"; cat "$work/audit/out"; exit 1; }
sleep 0.5
! pgrep -f "$work/audit/audit-build" > /dev/null || { echo "the stopped audit left its build running"; exit 1; }
echo "SIGTERM to the audit: it stops, says so, and leaves nothing running"
# A run killed outright (no checkpoint) has its series on disk up to its last progress interval, quiet or
# not: a few rows of this channel, with no checkpoint to flush them, fill far less than the stream's buffer.
rm -rf "$work/killed"
"$sim" "${args[@]}" --set run.duration=300 --set output.series_every=1 --set output.snapshot_every=150 \
  --set output.checkpoint_every=300 --out "$work/killed" --quiet --progress-every 0.2 &
killed=$!
sleep 3
kill -KILL "$killed"
wait "$killed" 2> /dev/null || true
test ! -e "$work/killed/finished.txt" || { echo "the run to be killed finished first: make it longer"; exit 1; }
rows=$(grep -c '^[0-9]' "$work/killed/series.csv" || true)
test "$rows" -gt 1 || { echo "SIGKILL after 3 s: $rows rows of the series on disk"; exit 1; }
echo "SIGKILL: the series on disk up to the last progress interval ($rows rows)"
