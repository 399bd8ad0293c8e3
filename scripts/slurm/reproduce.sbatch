#!/usr/bin/env bash
# pi2grasp on Slurm: one script, two roles (submitted by scripts/slurm/submit.sh).
#  - As a job-array task: runs line SLURM_ARRAY_TASK_ID + 1 of the jobs file given as $1 (written by
#    `pi2grasp reproduce NAME... --emit-jobs FILE`: one `pi2grasp learn ...` command a line, one learning
#    session each). Submit with --cpus-per-task equal to the --threads of those lines.
#  - Otherwise (the final, dependent job): runs its arguments, `pi2grasp reproduce NAME... ...`, which finds
#    the sessions complete and only analyses and draws.
#SBATCH --job-name=pi2grasp
set -euo pipefail
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  jobs_file="${1:?usage: reproduce.sbatch JOBS_FILE (as an array task)}"
  line="$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$jobs_file")"
  if [ -z "$line" ]; then
    echo "reproduce.sbatch: $jobs_file has no line $((SLURM_ARRAY_TASK_ID + 1))" >&2
    exit 1
  fi
  echo "task $SLURM_ARRAY_TASK_ID on $(hostname): $line" >&2
  exec sh -c "$line"
else
  [ $# -gt 0 ] || { echo "usage: reproduce.sbatch PI2GRASP reproduce ARGS... (final job)" >&2; exit 2; }
  exec "$@"
fi
