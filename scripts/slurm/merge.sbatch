#!/usr/bin/env bash
# Joins the shards of OUT into OUT/map.csv (the bytes one run would write) and draws
# OUT/map.png; refuses shards of different maps and names missing rows.
#
#   sbatch --dependency=afterok:JOBID scripts/slurm/merge.sbatch OUT
#SBATCH --job-name=backlash-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
#SBATCH --output=backlash-merge-%j.log
set -euo pipefail
out=${1:?usage: sbatch merge.sbatch OUT}
exec "${BACKLASH:-backlash}" merge "$out"/shard-*.csv --output "$out/map.csv" --plot "$out/map.png"
