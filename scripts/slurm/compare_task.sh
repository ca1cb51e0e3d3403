#!/usr/bin/env bash
# One task of compare_array.sh's job array: line SLURM_ARRAY_TASK_ID of JOBS_TXT, run by bash.
#   sbatch --array=1-N compare_task.sh OUT/jobs.txt
#SBATCH --cpus-per-task=1
set -euo pipefail
line=$(sed -n "${SLURM_ARRAY_TASK_ID:?not a task of a job array}p" "${1:?usage: compare_task.sh JOBS_TXT}")
if [ -z "$line" ]; then
  echo "compare_task.sh: $1 has no line $SLURM_ARRAY_TASK_ID" >&2
  exit 2
fi
echo "task $SLURM_ARRAY_TASK_ID on $(hostname): $line"
exec bash -c "$line"
