#!/bin/bash
# One task of a job array = one shard of a cartpend study:
#   cartpend run --shard $TASK/$N CASES -o OUT
# Submitted by scripts/slurm/submit.sh (which sets --array=1-N and the
# variables below); by hand:
#   CARTPEND_OUT=/shared/out sbatch --array=1-16 shard.sbatch /shared/out.slurm/cases/study.yaml
# Each task writes only OUT/.results/<key>/ folders, each published by one
# atomic rename, so the tasks may run at once on different nodes that share
# nothing but the output folder (NFS): no lock files, no clocks.
#
# Resources per task, one shard: cartpend runs its cases on
# --cpus-per-task threads (-j), about 100 MB of memory per thread for the
# analysis of a case, and a case with the exact response costs ~10 CPU-s.
#SBATCH --job-name=cartpend-shard
#SBATCH --cpus-per-task=4      # threads per shard (passed to cartpend -j)
#SBATCH --mem-per-cpu=500M     # per thread; generous for one case at a time
#SBATCH --time=04:00:00        # per shard: (cases/N) x ~10 s / cpus, with margin
#SBATCH --requeue              # a preempted shard is rerun; stored cases are skipped
set -euo pipefail
: "${CARTPEND_OUT:?set CARTPEND_OUT to the shared output folder}"
cartpend=${CARTPEND:-cartpend}
# the array may be 1-N or start elsewhere: shard numbers run 1..N
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=1-N)}
i=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
exec "$cartpend" run --shard "$i/$n" -j "${SLURM_CPUS_PER_TASK:-1}" -o "$CARTPEND_OUT" \
  ${CARTPEND_FLAGS:-} "$@"
