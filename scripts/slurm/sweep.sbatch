#!/bin/bash
# One shard of a snake-run sweep per task of a Slurm job array (docs/sweeps.md):
#
#   sbatch --array=0-$((N-1)) scripts/slurm/sweep.sbatch SCENARIO SEEDS OUT
#   snake-run --merge OUT/shard-* --out OUT        # once every task has ended
#
# Task I of the N runs the fields k with k mod N = I into OUT/shard-I (OUT on a file
# system every node sees), with a worker per CPU Slurm gave it (--cpus-per-task).  A task
# that is requeued or submitted again resumes its shard from OUT/shard-I/fields.jsonl.
# snake-run: $SNAKE_RUN, else build/bin/snake-run under the submission folder, else PATH.
#SBATCH --job-name=snake-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: sbatch --array=0-(N-1) sweep.sbatch SCENARIO SEEDS OUT" >&2
  exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?not a job array task: submit with sbatch --array=0-(N-1)}"
# the shards are numbered 0..N-1: N is the array's task count, and the array must be
# 0-(N-1) (a throttle %M is fine); tasks resubmitted alone (--array=3,17) say N in
# SWEEP_SHARDS (sbatch --export=ALL,SWEEP_SHARDS=N)
n=${SWEEP_SHARDS:-$SLURM_ARRAY_TASK_COUNT}
if [ -z "${SWEEP_SHARDS:-}" ] &&
   { [ "$SLURM_ARRAY_TASK_MIN" -ne 0 ] || [ "$SLURM_ARRAY_TASK_MAX" -ne $((n - 1)) ]; }; then
  echo "sweep.sbatch: the array is $SLURM_ARRAY_TASK_MIN-$SLURM_ARRAY_TASK_MAX with $n tasks, not 0-$((n - 1)): submit --array=0-(N-1), or set SWEEP_SHARDS=N" >&2
  exit 2
fi
run=${SNAKE_RUN:-}
if [ -z "$run" ]; then
  if [ -x "${SLURM_SUBMIT_DIR:-.}/build/bin/snake-run" ]; then run=${SLURM_SUBMIT_DIR:-.}/build/bin/snake-run; else run=snake-run; fi
fi
exec "$run" --sweep "$1" --seeds "$2" --shard "$SLURM_ARRAY_TASK_ID/$n" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$3/shard-$SLURM_ARRAY_TASK_ID"
