#!/bin/bash
# The report after all shards (submitted with --dependency=afterok:<array
# job>): a plain `cartpend run` over the same case files.  It takes every
# case a shard stored in OUT/.results, computes only what is missing, and
# writes the report (figures, pages, index) into OUT in one atomic swap.
#SBATCH --job-name=cartpend-report
#SBATCH --cpus-per-task=4      # group figures and pages in parallel
#SBATCH --mem-per-cpu=1G
#SBATCH --time=01:00:00
set -euo pipefail
: "${CARTPEND_OUT:?set CARTPEND_OUT to the shared output folder}"
cartpend=${CARTPEND:-cartpend}
exec "$cartpend" run -j "${SLURM_CPUS_PER_TASK:-1}" -o "$CARTPEND_OUT" ${CARTPEND_FLAGS:-} "$@"
