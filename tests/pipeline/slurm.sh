#!/usr/bin/env bash
# The campaign on Slurm: a one-node cluster on this machine (munged, slurmctld, slurmd with a generated
# slurm.conf, on free ports, in a scratch directory), the smoke preset through it in segments of 1.5 time
# units so that jobs stop, checkpoint and resubmit themselves, and the runs and results compared byte for byte
# with the same preset run here. Installs slurm-wlm and munge when missing; stops its daemons on exit.
set -euo pipefail
root=$1 build=$2
cd "$root"
pipeline/install-deps.sh --slurm
work="$build/test-scratch/slurm"
cluster="$work/cluster"
rm -rf "$work" && mkdir -p "$cluster/state" "$cluster/spool"
stop_cluster() {
  for pid in slurmd slurmctld munged; do
    [ -f "$cluster/$pid.pid" ] && kill "$(cat "$cluster/$pid.pid")" 2>/dev/null || true
  done
}
trap stop_cluster EXIT

read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
user=$(id -un) host=$(hostname -s)
cpus=$(slurmd -C | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' | head -1)
mungekey -c -k "$cluster/munge.key"
munged --force --key-file="$cluster/munge.key" --socket="$cluster/munge.socket" --log-file="$cluster/munged.log" \
  --pid-file="$cluster/munged.pid" --seed-file="$cluster/munged.seed"
cat > "$cluster/slurm.conf" <<CONF
ClusterName=flatchute-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$cluster/munge.socket
CredType=cred/munge
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/slurmctld.log
SlurmdLogFile=$cluster/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$cluster/slurm.conf"
slurmctld -i
slurmd
for _ in $(seq 60); do sinfo --noheader --states=idle 2>/dev/null | grep -q test && break; sleep 0.5; done
sinfo --noheader --states=idle | grep -q test || { echo "the test cluster did not come up"; cat "$cluster"/*.log; exit 1; }

campaign=(/usr/bin/python3 -m pipeline.campaign run --preset smoke --build "$build")
"${campaign[@]}" --work "$work/here" --hours 1 > "$work/here.log"
# Segments of 1.5 of the runs' 3.5 time units: every job but each run's last stops and resubmits itself.
timeout 900 "${campaign[@]}" --work "$work/slurm" --scheduler slurm --time 10 --grace 60 --segment-time 1.5 --wait \
  > "$work/slurm.log"
/usr/bin/python3 -m pipeline.campaign status --preset smoke --build "$build" --work "$work/slurm" --scheduler slurm

resubmitted=$(cat "$work"/slurm/runs/smoke/*.slurm.log | grep -c "next segment is job" || true)
test "$resubmitted" -gt 0 || { echo "no job was stopped and resubmitted "; exit 1; }
for run in $(sed 1d data/runs/smoke/manifest.csv | cut -d, -f1); do
  test -e "$work/slurm/runs/smoke/$run.done" || { echo "$run did not finish on Slurm"; cat "$work/slurm/runs/smoke/$run.slurm.log"; exit 1; }
done
diff -r -x "*.log" -x "*.done" "$work/here/runs" "$work/slurm/runs" || { echo "the runs on Slurm differ from the runs here"; exit 1; }
diff -r "$work/here/results" "$work/slurm/results" || { echo "the results on Slurm differ from the results here"; exit 1; }
echo "smoke preset on Slurm: $resubmitted segments stopped and resubmitted; runs and results the same bytes as here"
