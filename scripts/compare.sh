#!/usr/bin/env bash
# The comparison behind the README's results table: simulate the scenarios, run the
# VINS-Fusion-like baseline (pnp + fixed 1.5 px) and the paper system (homography + dynamic) on
# each (the full comparison also the two ablations), evaluate, and write OUT/compare.md and
# OUT/compare.csv.
#   scripts/compare.sh [--short] [OUT]    (default OUT: results/ or results-short/)
# --short is what CI runs: the two take-off scenarios cut to 12 s.
set -euo pipefail
cd "$(dirname "$0")/.."
short=0
if [ "${1:-}" = "--short" ]; then
  short=1
  shift
fi
out=${1:-$([ $short -eq 1 ] && echo results-short || echo results)}
hvio=./build/hvio
[ -x "$hvio" ] || bash scripts/build.sh

datasets=()
simulate() {  # name scenario [--set ...]
  local name=$1 scenario=$2
  shift 2
  local extra=()
  [ $short -eq 1 ] && extra=(--duration 12)
  "$hvio" -q simulate --scenario "configs/sim/$scenario.yaml" --out "$out/datasets/$name" \
    "${extra[@]}" "$@" >/dev/null
  datasets+=(--dataset "$out/datasets/$name")
}

mkdir -p "$out/datasets"
simulate vertical_helipad vertical_takeoff --set scene=helipad
simulate oblique_asphalt oblique_takeoff --set scene=asphalt
if [ $short -eq 0 ]; then
  simulate oblique_helipad oblique_takeoff --set scene=helipad
  simulate vertical_lawn vertical_takeoff --set scene=lawn
  simulate long_flight long_flight
fi
configs=(--config configs/baseline.yaml --config configs/paper.yaml)
# The full comparison adds the two ablations, which separate the initializer's effect from the
# pixel deviation's.
if [ $short -eq 0 ]; then
  configs+=(--config configs/homography_fixed.yaml --config configs/pnp_dynamic.yaml)
fi
"$hvio" -q compare "${datasets[@]}" "${configs[@]}" --out "$out"
