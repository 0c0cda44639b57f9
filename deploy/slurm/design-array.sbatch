#!/bin/bash
# One part of a `gearphase design` search per array task (docs/design-explorer.md, "On a Slurm
# cluster"). Submit with submit.sh beside this file, or by hand:
#   sbatch --array=1-N design-array.sbatch N OUT_DIR DESIGN_OPTIONS...
# Task K of the array computes part K of N into OUT_DIR/part-K-of-N.jsonl (OUT_DIR on a file
# system every node shares); a task that is requeued after a stop continues from its journal,
# and one task can be run again alone (sbatch --array=K design-array.sbatch N OUT_DIR ...).
# GEARPHASE names the binary (default: gearphase on the PATH).
#SBATCH --job-name=gearphase-design
#SBATCH --cpus-per-task=2
#SBATCH --output=gearphase-design-%A_%a.out
set -euo pipefail
usage="usage: sbatch --array=1-N design-array.sbatch N OUT_DIR DESIGN_OPTIONS..."
n=${1:?$usage}
out=${2:?$usage}
shift 2
k=${SLURM_ARRAY_TASK_ID:?design-array.sbatch runs as an array task: $usage}
resume=()
if [ -e "$out/part-$k-of-$n.partial" ]; then
  resume=(--resume)
fi
# the grid runner's threads: the cores Slurm gave the task
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-2}
# --yes: the part's size was chosen when the array was submitted
exec "${GEARPHASE:-gearphase}" design "$@" --shard "$k/$n" --out "$out" --yes "${resume[@]}"
