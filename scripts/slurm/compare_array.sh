#!/usr/bin/env bash
# Submits the runs of a planned comparison (`hvio compare ... --plan-only --out OUT`) as a Slurm
# job array, one line of OUT/jobs.txt per task, and a collect job that starts once every task
# has ended, however it ended (`hvio compare --collect OUT`).
#   scripts/slurm/compare_array.sh OUT [--limit N] [--wait]
# --limit N: at most N tasks at once (sbatch --array=1-COUNT%N; default 64).
# --wait: return when the collect job has ended, with its exit status (0: every run evaluated).
# Logs: OUT/slurm/run_<task>.log per task, OUT/slurm/collect.log. Partition, time limit, account
# and the like come from sbatch's environment (SBATCH_PARTITION, SBATCH_TIMELIMIT, ...).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=""
limit=64
wait=0
while [ $# -gt 0 ]; do
  case "$1" in
    --limit)
      limit=${2:-}
      if ! [[ $limit =~ ^[1-9][0-9]*$ ]]; then
        echo "compare_array.sh: --limit needs a positive number, not '$limit'" >&2
        exit 2
      fi
      shift 2
      ;;
    --wait)
      wait=1
      shift
      ;;
    -*)
      echo "compare_array.sh: unknown option $1" >&2
      exit 2
      ;;
    *)
      if [ -n "$out" ]; then
        echo "compare_array.sh: one compare output folder, not '$out' and '$1'" >&2
        exit 2
      fi
      out=$1
      shift
      ;;
  esac
done
if [ -z "$out" ]; then
  echo "usage: compare_array.sh OUT [--limit N] [--wait]" >&2
  exit 2
fi
if [ ! -f "$out/jobs.txt" ] || [ ! -f "$out/plan.json" ]; then
  echo "compare_array.sh: $out: no jobs.txt and plan.json (make them with hvio compare ... --plan-only --out $out)" >&2
  exit 2
fi
out=$(cd "$out" && pwd)
count=$(wc -l < "$out/jobs.txt")
if [ "$count" -eq 0 ]; then
  echo "compare_array.sh: $out/jobs.txt has no runs" >&2
  exit 2
fi
# The hvio that planned the runs collects them.
hvio=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["executable"])' \
  "$out/plan.json")
mkdir -p "$out/slurm"
array=$(sbatch --parsable --job-name=hvio-runs --array="1-$count%$limit" \
  --output="$out/slurm/run_%a.log" "$here/compare_task.sh" "$out/jobs.txt")
array=${array%%;*}
echo "runs: job array $array, $count tasks, logs in $out/slurm/"
printf -v collect '%q compare --collect %q' "$hvio" "$out"
job=$(sbatch --parsable --job-name=hvio-collect --dependency="afterany:$array" \
  --output="$out/slurm/collect.log" --wrap="$collect")
job=${job%%;*}
echo "collect: job $job, log $out/slurm/collect.log"
[ "$wait" -eq 1 ] || exit 0
# sbatch --wait polls ever more slowly (up to 32 s apart); this asks twice a second until the
# collect job has ended. A query the controller does not answer (a busy or just started
# slurmctld) is asked again; 120 unanswered in a row (a minute) are an error.
unanswered=0
while :; do
  info=$(scontrol show job "$job" 2>/dev/null || true)
  state=$(sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' <<<"$info")
  case $state in
    "")
      unanswered=$((unanswered + 1))
      if [ $unanswered -ge 120 ]; then
        echo "compare_array.sh: slurmctld does not say how collect job $job is (see its log)" >&2
        exit 1
      fi
      ;;
    PENDING | CONFIGURING | RUNNING | COMPLETING | SUSPENDED | REQUEUED | RESIZING) unanswered=0 ;;
    *) break ;;
  esac
  sleep 0.5
done
code=$(sed -n 's/.* ExitCode=\([0-9]*\):.*/\1/p' <<<"$info")
if [ "$state" != COMPLETED ] && [ "${code:-0}" -eq 0 ]; then
  echo "compare_array.sh: collect job $job ended $state" >&2
  exit 1
fi
exit "${code:-1}"
