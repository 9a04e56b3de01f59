#!/usr/bin/env bash
# A parameter map in N shards on one machine or over SSH, without Slurm: GNU parallel runs
# the shards (xargs -P where parallel is missing), then they are merged and drawn.
#
#   scripts/slurm/parallel.sh N OUT MAP-ARGUMENTS...
#   e.g. scripts/slurm/parallel.sh 4 runs/fm --preset table1_b01 --x omega=0.2:2:200 --y mean_force=0:0.05:100
#
# JOBS shards run at once (default 1, since each shard already uses every core; with
# PARALLEL_OPTIONS="--sshloginfile hosts" GNU parallel spreads them over machines that have
# backlash and share OUT).
set -euo pipefail
n=${1:?usage: parallel.sh N OUT MAP-ARGUMENTS...}
out=${2:?usage: parallel.sh N OUT MAP-ARGUMENTS...}
shift 2
case $n in '' | *[!0-9]* | 0) echo "parallel.sh: N must be a whole number >= 1, not '$n'" >&2; exit 2 ;; esac
bin=${BACKLASH:-backlash}
"$bin" map "$@" --shard "1/$n" --check >/dev/null
mkdir -p "$out"
if command -v parallel >/dev/null; then
    # -q: the map's arguments reach backlash as they are, unsplit.
    # shellcheck disable=SC2086
    parallel -q --halt now,fail=1 -j "${JOBS:-1}" ${PARALLEL_OPTIONS:-} \
        "$bin" map "$@" --shard "{}/$n" --output "$out/shard-{}.csv" ::: $(seq "$n")
else
    seq "$n" | xargs -P "${JOBS:-1}" -I{} "$bin" map "$@" --shard "{}/$n" --output "$out/shard-{}.csv"
fi
"$bin" merge "$out"/shard-*.csv --output "$out/map.csv" --plot "$out/map.png"
echo "$out/map.csv, $out/map.png"
