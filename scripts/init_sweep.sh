#!/usr/bin/env bash
# The paper's claim where it says it matters (issue 16): the init window of the baseline (pnp),
# the paper (homography) and paper_refined against the start height estimator.init.start_height_m
# (0.3, 0.5, 1, 2, 3 m), on the vertical and oblique take-offs over the three scenes, for seeds
# that chose no default (5-8 unless --seeds). Writes OUT/init_sweep.md (scripts/init_table.py).
#   scripts/init_sweep.sh [--seeds "5 6 7 8"] [--update-results | --check-results] [OUT]
#     (default OUT: results-init/)
# --update-results / --check-results: as compare.sh, for the section `init_sweep.sh` of
# docs/results.md (with other seeds than the default: `init_sweep.sh --seeds "5 6 7"`).
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="5 6 7 8"
seeds_given=""
results=""
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds)
      seeds=${2:-}
      seeds_given=1
      if ! [[ $seeds =~ ^[0-9]+( [0-9]+)*$ ]]; then
        echo "init_sweep.sh: --seeds needs seeds separated by spaces, not '$seeds'" >&2
        exit 2
      fi
      shift 2
      ;;
    --update-results | --check-results)
      if [ -n "$results" ]; then
        echo "init_sweep.sh: --update-results and --check-results exclude each other" >&2
        exit 2
      fi
      results=${1#--}
      results=${results%-results}
      shift
      ;;
    -*)
      echo "init_sweep.sh: unknown option $1" >&2
      exit 2
      ;;
    *) break ;;
  esac
done
if [ $# -gt 1 ]; then
  echo "init_sweep.sh: one output folder after the options, not: $*" >&2
  exit 2
fi
out=${1:-results-init}
hvio=./build/hvio
[ -x "$hvio" ] || bash scripts/build.sh
datasets=()
mkdir -p "$out/datasets"
for seed in $seeds; do
  for scene in helipad asphalt lawn; do
    for takeoff in vertical oblique; do
      name=${takeoff}_${scene}_s$seed
      "$hvio" -q simulate --scenario "configs/sim/${takeoff}_takeoff.yaml" --out "$out/datasets/$name" \
        --set scene=$scene --seed "$seed" >/dev/null
      datasets+=(--dataset "$out/datasets/$name")
    done
  done
done
"$hvio" -q compare "${datasets[@]}" --config configs/baseline.yaml --config configs/paper.yaml \
  --config configs/paper_refined.yaml --sweep estimator.init.start_height_m=0.3,0.5,1,2,3 \
  --no-plots --no-report --out "$out" >/dev/null || {
  rc=$?
  # 1: a run failed and its row says why; anything else stops here.
  [ $rc -eq 1 ] || exit $rc
}
/usr/bin/python3 scripts/init_table.py "$out" >"$out/init_sweep.md"
if [ -n "$results" ]; then
  key="init_sweep.sh"
  [ -n "$seeds_given" ] && key+=" --seeds $seeds"
  /usr/bin/python3 scripts/results_section.py "$results" "$key" "$out/init_sweep.md" docs/results.md
fi
