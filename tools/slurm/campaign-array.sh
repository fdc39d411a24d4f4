#!/usr/bin/env bash
# A railcosim campaign as a Slurm job array: task i of n runs the i-th deterministic share of the
# runs into its own folder; a last job merges the folders. Every share is resumable: a task that
# is requeued (preemption, node failure) keeps what it recorded and runs only the rest.
#
#   sbatch --array=1-16 tools/slurm/campaign-array.sh scenarios/campaigns/energy-limited-monte-carlo.yaml results/mc
#   # when all tasks are done:
#   railcosim merge results/mc results/mc.shard-*-of-16
#
# Or with a dependency, in one go:
#   jid=$(sbatch --parsable --array=1-16 tools/slurm/campaign-array.sh FILE OUT)
#   sbatch --dependency=afterok:$jid --wrap "railcosim merge OUT OUT.shard-*-of-16"
#
# For MPI instead (one allocation, rank 0 records, dynamic balancing across nodes):
#   srun --mpi=pmix -n 64 railcosim campaign FILE --out OUT --mpi      (or mpirun -np 64 ...)
#SBATCH --job-name=railcosim-campaign
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --requeue
set -euo pipefail
file="$1"
out="$2"
n="${SLURM_ARRAY_TASK_COUNT:?run under sbatch --array}"
i="$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))"
exec railcosim campaign "$file" --out "$out.shard-$i-of-$n" --shard "$i/$n" -j "${SLURM_CPUS_PER_TASK:-1}"
