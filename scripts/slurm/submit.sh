#!/usr/bin/env bash
# Submits a parameter map as a Slurm job array of N shards and its merge, which starts when
# every shard has succeeded. Prints the two job ids.
#
#   scripts/slurm/submit.sh N OUT MAP-ARGUMENTS...
#   e.g. scripts/slurm/submit.sh 8 runs/fm --preset table1_b01 --x omega=0.2:2:400 --y mean_force=0:0.05:200
#
# Extra sbatch options (partition, account, time) go in SBATCH_OPTIONS.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
n=${1:?usage: submit.sh N OUT MAP-ARGUMENTS...}
out=${2:?usage: submit.sh N OUT MAP-ARGUMENTS...}
shift 2
case $n in '' | *[!0-9]* | 0) echo "submit.sh: N must be a whole number >= 1, not '$n'" >&2; exit 2 ;; esac
# The map is checked here, before anything is queued: a bad argument fails now, in one line.
"${BACKLASH:-backlash}" map "$@" --shard "1/$n" --check >/dev/null
mkdir -p "$out"
# shellcheck disable=SC2086
array=$(sbatch --parsable ${SBATCH_OPTIONS:-} --array="1-$n" "$here/map.sbatch" "$out" "$@")
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_OPTIONS:-} --dependency="afterok:${array%%;*}" "$here/merge.sbatch" "$out")
echo "shards: job $array (1-$n), merge: job $merge -> $out/map.csv, $out/map.png"
