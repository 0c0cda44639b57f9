#!/bin/bash
# Submit a `gearphase design` search to Slurm as an array of N parts and a merge job that runs
# once all of them have succeeded (docs/design-explorer.md, "On a Slurm cluster").
#   deploy/slurm/submit.sh N OUT_DIR DESIGN_OPTIONS...
# e.g. deploy/slurm/submit.sh 16 /scratch/ratio4 --ratio 4 --teeth-min 14 --teeth-max 60 \
#        --omega 0.3:1.5:25
# Prints "array=ID merge=ID". Partition, time limit and account come from Slurm's own input
# variables (SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...); GEARPHASE names the binary.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
n=${1:?usage: submit.sh N OUT_DIR DESIGN_OPTIONS...}
out=${2:?usage: submit.sh N OUT_DIR DESIGN_OPTIONS...}
shift 2
case $n in
  '' | *[!0-9]* | 0) echo "submit.sh: N must be a whole number >= 1, got '$n'" >&2; exit 2 ;;
esac
mkdir -p "$out"
out=$(cd "$out" && pwd)
array=$(sbatch --parsable --array="1-$n" "$here/design-array.sbatch" "$n" "$out" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" "$here/design-merge.sbatch" "$out")
merge=${merge%%;*}
echo "array=$array merge=$merge"
