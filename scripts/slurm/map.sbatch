#!/usr/bin/env bash
# One shard of a parameter map, as a task of a Slurm job array: task K of N computes rows
# K-1, K-1+N, ... of the map and writes OUT/shard-K.csv (atomically: a task that is killed
# leaves no half file, and `merge` names its rows as missing).
#
#   sbatch --array=1-N scripts/slurm/map.sbatch OUT MAP-ARGUMENTS...
#   e.g. sbatch --array=1-8 scripts/slurm/map.sbatch runs/fm --preset table1_b01 \
#            --x omega=0.2:2:400 --y mean_force=0:0.05:200
#
# BACKLASH is the program (default: backlash on PATH). submit.sh submits this and the merge.
#SBATCH --job-name=backlash-map
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=backlash-map-%A_%a.log
set -euo pipefail
out=${1:?usage: sbatch --array=1-N map.sbatch OUT MAP-ARGUMENTS...}
shift
: "${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=1-N}"
count=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}
# Rows of the shard run on the task's cores.
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
mkdir -p "$out"
exec "${BACKLASH:-backlash}" map "$@" --shard "$SLURM_ARRAY_TASK_ID/$count" --output "$out/shard-$SLURM_ARRAY_TASK_ID.csv"
