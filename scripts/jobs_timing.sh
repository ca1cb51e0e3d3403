#!/usr/bin/env bash
# What `hvio compare --jobs 2` saves against `--jobs 1` on this machine, on the README's
# comparison: the four configs (baseline, paper and the two ablations) on every dataset in
# DATASETS (the sixteen take-offs of `compare.sh --seeds 4`: results-seeds/datasets). The two
# run alternately, ROUNDS times each, into one output folder; every compare.md and compare.csv
# must equal the first but for the real-time factor. Writes OUT/timing.md (wall times, ratio).
#   scripts/jobs_timing.sh [--rounds N] [--update-results] DATASETS [OUT]
# OUT defaults to DATASETS/../jobs_timing; HVIO names the binary (default build/hvio).
# --update-results writes timing.md into its section of docs/results.md.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=1
update=0
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds)
      rounds=${2:-}
      if ! [[ $rounds =~ ^[1-9][0-9]*$ ]]; then
        echo "jobs_timing.sh: --rounds needs a positive number, not '$rounds'" >&2
        exit 2
      fi
      shift 2
      ;;
    --update-results)
      update=1
      shift
      ;;
    -*)
      echo "jobs_timing.sh: unknown option $1" >&2
      exit 2
      ;;
    *) break ;;
  esac
done
if [ $# -lt 1 ] || [ $# -gt 2 ] || [ ! -d "$1" ]; then
  echo "usage: jobs_timing.sh [--rounds N] [--update-results] DATASETS [OUT]" >&2
  exit 2
fi
datasets=()
for d in "$1"/*/; do [ -d "$d/mav0" ] && datasets+=(--dataset "${d%/}"); done
if [ ${#datasets[@]} -eq 0 ]; then
  echo "jobs_timing.sh: no ASL dataset (a folder with mav0/) in $1" >&2
  exit 2
fi
out=${2:-$1/../jobs_timing}
hvio=${HVIO:-./build/hvio}
[ -x "$hvio" ] || bash scripts/build.sh
configs=(--config configs/baseline.yaml --config configs/paper.yaml
  --config configs/homography_fixed.yaml --config configs/pnp_dynamic.yaml)
mkdir -p "$out"
count=$((${#datasets[@]} / 2))

untimed() {  # compare.md or compare.csv without the real-time factor
  /usr/bin/python3 - "$1" <<'PY'
import csv, sys
path = sys.argv[1]
if path.endswith(".csv"):
    rows = list(csv.reader(open(path)))
    drop = rows[0].index("real_time_factor")
    for r in rows:
        print(",".join(v for i, v in enumerate(r) if i != drop))
else:
    sys.path.insert(0, "scripts")
    import results_section
    print("\n".join(results_section.without_timing(open(path).read().splitlines())))
PY
}

table=()
for round in $(seq "$rounds"); do
  row="| $round |"
  for jobs in 1 2; do
    start=$(date +%s.%N)
    "$hvio" -q compare "${datasets[@]}" "${configs[@]}" --jobs "$jobs" --out "$out/compare" >/dev/null
    end=$(date +%s.%N)
    seconds=$(/usr/bin/python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$start" "$end")
    row+=" $seconds |"
    eval "t$jobs=$seconds"
    for f in compare.md compare.csv; do
      untimed "$out/compare/$f" > "$out/$f.now"
      if [ -f "$out/$f.first" ]; then
        if ! diff -q "$out/$f.first" "$out/$f.now" >/dev/null; then
          echo "jobs_timing.sh: $f of --jobs $jobs (round $round) differs from the first" >&2
          exit 1
        fi
      else
        mv "$out/$f.now" "$out/$f.first"
      fi
    done
    echo "jobs_timing.sh: round $round, --jobs $jobs: $seconds s" >&2
  done
  ratio=$(/usr/bin/python3 -c "import sys; print(f'{float(sys.argv[2]) / float(sys.argv[1]):.2f}')" "$t1" "$t2")
  table+=("$row $ratio |")
done
{
  echo "# --jobs 1 and --jobs 2"
  echo
  echo "$((count * 4)) runs ($count datasets x 4 configs, plots drawn) on $(nproc) cores, hvio" \
    "$(git rev-parse --short HEAD); compare.md and compare.csv the same in every round and for" \
    "either --jobs, but for the real-time factor."
  echo
  echo "| round | --jobs 1 [s] | --jobs 2 [s] | --jobs 2 / --jobs 1 |"
  echo "|---|---|---|---|"
  printf '%s\n' "${table[@]}"
} > "$out/timing.md"
cat "$out/timing.md"
if [ $update -eq 1 ]; then
  /usr/bin/python3 scripts/results_section.py update "jobs_timing.sh" "$out/timing.md" docs/results.md
fi
