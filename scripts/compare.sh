#!/usr/bin/env bash
# The comparisons behind docs/results.md: simulate the scenarios, run the
# VINS-Fusion-like baseline (pnp + fixed 1.5 px) and the paper system (homography + dynamic) on
# each (the full and seed comparisons also paper_refined and the ablations), evaluate, and write
# OUT/compare.md and OUT/compare.csv.
#   scripts/compare.sh [--short | --seeds N] [--albedo-cache] [--update-results | --check-results]
#                      [OUT]
#     (default OUT: results/, results-short/ or results-seeds/; with --albedo-cache, -cache added)
# --short is what CI runs: the two take-off scenarios cut to 12 s.
# --seeds N: the four take-offs with seeds 1..N each (textures, noise, vibration), all four
#   configs; compare.md's summary then says how often each config beats the baseline.
# --albedo-cache: draw the datasets with the faster albedo cache (render.albedo_cache_mb=256)
#   instead of hvio simulate's default reference renderer, which docs/results.md's tables use.
# --update-results: write OUT/compare.md into its section of docs/results.md (the lines between
#   `<!-- begin: compare.sh ARGS -->` and `<!-- end: ... -->`, ARGS the mode options above);
#   --check-results: fail if that section differs from OUT/compare.md but for the timing columns
#   (CI, so that the published table cannot drift from what the code makes).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=full
seeds=1
renderer=()
results=""
while [ $# -gt 0 ]; do
  case "$1" in
    --short | --seeds)
      if [ $mode != full ]; then
        echo "compare.sh: --short and --seeds exclude each other and are given once" >&2
        exit 2
      fi
      if [ "$1" = --short ]; then
        mode=short
        shift
      else
        mode=seeds
        seeds=${2:-}
        if ! [[ $seeds =~ ^[1-9][0-9]*$ ]]; then
          echo "compare.sh: --seeds needs a positive number, not '$seeds'" >&2
          exit 2
        fi
        shift 2
      fi
      ;;
    --albedo-cache)
      renderer=(--set render.albedo_cache_mb=256)
      shift
      ;;
    --update-results | --check-results)
      if [ -n "$results" ]; then
        echo "compare.sh: --update-results and --check-results exclude each other" >&2
        exit 2
      fi
      results=${1#--}
      results=${results%-results}
      shift
      ;;
    -*)
      echo "compare.sh: unknown option $1" >&2
      exit 2
      ;;
    *) break ;;
  esac
done
if [ $# -gt 1 ]; then
  echo "compare.sh: one output folder after the options, not: $*" >&2
  exit 2
fi
case $mode in
  short) default_out=results-short ;;
  seeds) default_out=results-seeds ;;
  *) default_out=results ;;
esac
# The albedo cache's datasets go beside, not over, the reference renderer's.
[ ${#renderer[@]} -gt 0 ] && default_out+=-cache
out=${1:-$default_out}
hvio=./build/hvio
[ -x "$hvio" ] || bash scripts/build.sh

datasets=()
simulate() {  # name scenario [--set ...]
  local name=$1 scenario=$2
  shift 2
  local extra=()
  [ $mode = short ] && extra=(--duration 12)
  "$hvio" -q simulate --scenario "configs/sim/$scenario.yaml" --out "$out/datasets/$name" \
    "${renderer[@]}" "${extra[@]}" "$@" >/dev/null
  datasets+=(--dataset "$out/datasets/$name")
}

takeoffs() {  # suffix [--seed N]
  local suffix=$1
  shift
  simulate "vertical_helipad$suffix" vertical_takeoff --set scene=helipad "$@"
  simulate "oblique_asphalt$suffix" oblique_takeoff --set scene=asphalt "$@"
  simulate "oblique_helipad$suffix" oblique_takeoff --set scene=helipad "$@"
  simulate "vertical_lawn$suffix" vertical_takeoff --set scene=lawn "$@"
}

mkdir -p "$out/datasets"
case $mode in
  short)
    simulate vertical_helipad vertical_takeoff --set scene=helipad
    simulate oblique_asphalt oblique_takeoff --set scene=asphalt
    ;;
  seeds)
    for seed in $(seq 1 "$seeds"); do takeoffs "_s$seed" --seed "$seed"; done
    ;;
  *)
    takeoffs ""
    simulate long_flight long_flight
    ;;
esac
configs=(--config configs/baseline.yaml --config configs/paper.yaml)
# The full and seed comparisons add hvio's corrections (paper_refined) and the ablations, which
# separate the initializer's effect from the pixel deviation's.
if [ $mode != short ]; then
  configs+=(--config configs/paper_refined.yaml --config configs/homography_fixed.yaml
    --config configs/pnp_dynamic.yaml --config configs/pnp_predicted.yaml)
fi
"$hvio" -q compare "${datasets[@]}" "${configs[@]}" --out "$out"
if [ -n "$results" ]; then
  key="compare.sh"
  case $mode in
    short) key+=" --short" ;;
    seeds) key+=" --seeds $seeds" ;;
  esac
  [ ${#renderer[@]} -gt 0 ] && key+=" --albedo-cache"
  /usr/bin/python3 scripts/results_section.py "$results" "$key" "$out/compare.md" docs/results.md
fi
