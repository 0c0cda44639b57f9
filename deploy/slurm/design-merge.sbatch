#!/bin/bash
# Join the parts of a `gearphase design` search once every array task has succeeded (submit with
# --dependency=afterok:ARRAY_JOB; submit.sh does). Writes designs.csv, report.md and the figures
# into RESULT_DIR (default OUT_DIR), the same bytes as the unsharded search, and the ranked table
# into the job's output file.
#SBATCH --job-name=gearphase-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=gearphase-merge-%j.out
set -euo pipefail
out=${1:?usage: sbatch --dependency=afterok:ARRAY_JOB design-merge.sbatch OUT_DIR [RESULT_DIR]}
exec "${GEARPHASE:-gearphase}" design merge "$out" --out "${2:-$out}"
