#!/usr/bin/env bash
# The scale-out paths of `hvio compare` tested for real: a 4-run sweep (two configs, two feature
# budgets) on a short simulated take-off, run by `--jobs 2`, as a Slurm job array on a one-node
# cluster on this machine (scripts/slurm/local_cluster.sh), by GNU parallel, and with a run
# killed by SIGKILL and resumed. Every way must give the same compare.csv but for the timing
# column. Prints the wall time of each way. Installs slurm-wlm, munge and parallel if missing
# (needs root for the cluster), starts and stops the cluster itself.
#   scripts/test_scale_out.sh [WORK_DIR]   (default: a fresh temporary folder, removed after)
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
bash scripts/install_deps.sh --scale-out
hvio=$repo/build/hvio
[ -x "$hvio" ] || bash scripts/build.sh
keep=0
if [ $# -gt 0 ]; then
  keep=1
  mkdir -p "$1"
  work=$(cd "$1" && pwd)
else
  work=$(mktemp -d)
fi
out=$work/compare
cluster=$work/cluster
cleanup() {
  if [ -f "$cluster/slurmctld.pid" ] || [ -f "$cluster/slurmd.pid" ]; then
    bash "$repo/scripts/slurm/local_cluster.sh" stop "$cluster"
  fi
  if [ $keep -eq 0 ]; then rm -rf "$work"; fi
}
trap cleanup EXIT

fail() {
  echo "test_scale_out: FAILED: $*" >&2
  exit 1
}
seconds() { date +%s.%N; }
elapsed() { /usr/bin/python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$@"; }
# compare.csv without the timing column, so that the ways can be compared.
untimed() {
  /usr/bin/python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
drop = rows[0].index("real_time_factor")
for r in rows:
    print(",".join(v for i, v in enumerate(r) if i != drop))
PY
}

"$hvio" -q simulate --scenario configs/sim/vertical_takeoff.yaml --out "$work/takeoff" \
  --duration 12 --set scene=helipad >/dev/null
compare=(compare --dataset "$work/takeoff" --config configs/baseline.yaml
  --config configs/paper.yaml --sweep estimator.frontend.max_features=100,150 --no-plots
  --out "$out")

t0=$(seconds)
"$hvio" -q "${compare[@]}" --jobs 2 >/dev/null || fail "hvio compare --jobs 2"
t1=$(seconds)
untimed "$out/compare.csv" > "$work/jobs2.csv"
[ "$(grep -c ',ok,' "$work/jobs2.csv")" -eq 4 ] || fail "not 4 runs ok with --jobs 2"
echo "test_scale_out: --jobs 2: 4 runs in $(elapsed "$t0" "$t1") s"

# Slurm: plan, submit the array and the collect, wait for the collect.
"$hvio" -q "${compare[@]}" --plan-only >/dev/null
[ "$(wc -l < "$out/jobs.txt")" -eq 4 ] || fail "jobs.txt has not 4 lines"
cluster_env=$(bash scripts/slurm/local_cluster.sh start "$cluster") ||
  fail "the one-node Slurm cluster did not start (logs in $cluster)"
eval "$cluster_env"
t0=$(seconds)
slurm_logs() {  # what a failed Slurm step leaves, for the CI log
  for f in "$out"/slurm/*.log "$cluster"/slurmctld.log "$cluster"/slurmd.log; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }
  done
  squeue 2>&1 | tail -n 5
}
bash scripts/slurm/compare_array.sh "$out" --limit 2 --wait || {
  slurm_logs >&2
  fail "Slurm collect job failed (logs above)"
}
t1=$(seconds)
bash scripts/slurm/local_cluster.sh stop "$cluster"
[ -f "$out/slurm/run_4.log" ] || fail "no log of task 4"
untimed "$out/compare.csv" > "$work/slurm.csv"
diff "$work/jobs2.csv" "$work/slurm.csv" || fail "Slurm's compare.csv differs from --jobs 2's"
echo "test_scale_out: Slurm job array: 4 runs and the collect in $(elapsed "$t0" "$t1") s"

# GNU parallel on the same lines, then collect.
t0=$(seconds)
parallel --jobs 2 < "$out/jobs.txt" || fail "GNU parallel"
"$hvio" -q compare --collect "$out" >/dev/null || fail "collect after GNU parallel"
t1=$(seconds)
untimed "$out/compare.csv" > "$work/parallel.csv"
diff "$work/jobs2.csv" "$work/parallel.csv" || fail "GNU parallel's compare.csv differs"
echo "test_scale_out: GNU parallel: 4 runs and the collect in $(elapsed "$t0" "$t1") s"

# A run killed by SIGKILL mid-run: its row says so, --resume completes it and only it.
line=$(sed -n 2p "$out/jobs.txt")
run_dir=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["runs"][1]["run_dir"])' "$out/plan.json")
bash -c "$line" > "$work/killed.log" 2>&1 &
shell=$!
pid=""
for _ in $(seq 100); do
  # The hvio process itself (its command line starts with the binary), not the shell running the line.
  pid=$(pgrep -f -- "^$hvio( -[qv])? run --dataset .* --out $run_dir( |$)" | head -n 1) && break
  sleep 0.05
done
[ -n "$pid" ] || fail "the run did not start"
sleep 1  # mid-run
kill -KILL "$pid"
wait "$shell" && fail "the killed line exited 0"
if "$hvio" -q compare --collect "$out" >/dev/null; then fail "collect of a killed run exited 0"; fi
grep -q "killed by signal 9" "$out/compare.csv" || fail "the killed run's row does not say so"
"$hvio" compare --collect "$out" --resume --jobs 2 2> "$work/resume.log" >/dev/null ||
  fail "resume did not complete"
grep -q "resume: 1 of 4 runs to do" "$work/resume.log" || fail "resume did not run exactly one run"
untimed "$out/compare.csv" > "$work/resumed.csv"
diff "$work/jobs2.csv" "$work/resumed.csv" || fail "the resumed compare.csv differs"
echo "test_scale_out: a run killed by SIGKILL is a row that says so; --resume completed it"
echo "test_scale_out: --jobs 2, Slurm, GNU parallel and a resume give the same tables"
