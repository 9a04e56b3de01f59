#!/usr/bin/env bash
# Tries the Slurm scripts on this one machine: installs slurm-wlm and munge (needs root and
# apt), starts a one-node cluster on 127.0.0.1 (munged, slurmctld, slurmd, with a
# configuration in a temporary folder, never /etc/slurm), submits a small map in 3 shards with
# submit.sh, waits for the merge and checks it byte for byte against one run. It stops the
# daemons it started (by their pid files) and says where the logs are.
#
#   sudo scripts/slurm/try-local.sh
#
# BACKLASH is the program (default: target/release/backlash, built if missing).
set -euo pipefail
[ "$(id -u)" = 0 ] || { echo "try-local.sh: needs root (apt-get and the Slurm daemons)" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
export BACKLASH=${BACKLASH:-$repo/target/release/backlash}
[ -x "$BACKLASH" ] || (cd "$repo" && cargo build --release)
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    apt-get install -y -q slurm-wlm munge
fi

work=$(mktemp -d /tmp/backlash-slurm.XXXXXX)
chmod 755 "$work"
export SLURM_CONF=$work/slurm.conf
pids=()
stop() {
    set +e
    scontrol shutdown >/dev/null 2>&1
    sleep 1
    for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
    # Gone before the script ends: at most 10 s each.
    for pid in "${pids[@]}"; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    done
    echo "logs: $work"
}
trap stop EXIT

# munge: a key of our own, the daemon in our folder.
mkdir -p "$work/munge"
chown munge:munge "$work/munge"
key=$work/munge/munge.key
if command -v mungekey >/dev/null; then mungekey --create --keyfile="$key"; else dd if=/dev/urandom bs=1 count=1024 of="$key" 2>/dev/null; fi
chown munge:munge "$key"
chmod 400 "$key"
runuser -u munge -- munged --key-file="$key" --socket="$work/munge/munge.socket" \
    --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" --seed-file="$work/munge/seed"
pids+=("$(cat "$work/munge/munged.pid")")

host=$(hostname -s)
mkdir -p "$work/state" "$work/spool"
cat >"$SLURM_CONF" <<CONF
ClusterName=backlash-try
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=try Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -f "$SLURM_CONF"
sleep 1
pids+=("$(cat "$work/slurmctld.pid")")
slurmd -f "$SLURM_CONF"
sleep 1
pids+=("$(cat "$work/slurmd.pid")")
for _ in $(seq 30); do
    state=$(sinfo -h -o %t 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 1
done
[ "$state" = idle ] || { echo "try-local.sh: the node is '$state', not idle, after 30 s (see $work/slurmd.log)" >&2; exit 1; }

map=(--preset table1_b01 --x omega=0.5:1.2:8 --y mean_force=0:0.04:5)
out=$work/out
SBATCH_OPTIONS="--chdir=$work --cpus-per-task=1" "$here/submit.sh" 3 "$out" "${map[@]}"
for _ in $(seq 120); do
    [ -z "$(squeue -h 2>/dev/null)" ] && break
    sleep 1
done
[ -s "$out/map.csv" ] || { echo "try-local.sh: no merged map in $out (see $work/*.log)" >&2; exit 1; }
"$BACKLASH" map "${map[@]}" --output "$work/one-run.csv"
cmp "$out/map.csv" "$work/one-run.csv"
echo "try-local.sh: 3 Slurm shards merged into the bytes of one run: $out/map.csv, $out/map.png"
