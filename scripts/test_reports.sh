#!/usr/bin/env bash
# The outputs people take away, tested with the programs they open them with: a small comparison
# (the baseline and the paper on a 12 s simulated take-off, and on a damaged copy of it whose runs
# fail), its report.html and one run's eval report opened in headless Chromium
# (scripts/check_report.py: every image decoded, every table has rows, a click sorts, no console
# error, nothing fetched), a comparison whose runs all failed (its report says so), and
# compare.tex compiled by pdflatex (scripts/tex_standalone.sh). Screenshots and the PDF go to
# ARTIFACTS. Installs chromium and texlive-latex-recommended if missing.
#   scripts/test_reports.sh [WORK_DIR]   (default: a fresh temporary folder, removed after;
#                                         ARTIFACTS: $HVIO_ARTIFACTS, default WORK_DIR/artifacts
#                                         or results-reports/ without WORK_DIR)
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
bash scripts/install_deps.sh --reports
hvio=$repo/build/hvio
[ -x "$hvio" ] || bash scripts/build.sh
if [ $# -gt 0 ]; then
  mkdir -p "$1"
  work=$(cd "$1" && pwd)
  artifacts=${HVIO_ARTIFACTS:-$work/artifacts}
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  artifacts=${HVIO_ARTIFACTS:-$repo/results-reports}
fi
mkdir -p "$artifacts"
fail() {
  echo "test_reports: FAILED: $*" >&2
  exit 1
}

"$hvio" -q simulate --scenario configs/sim/vertical_takeoff.yaml --out "$work/takeoff" \
  --duration 12 --set scene=helipad >/dev/null
# The damaged copy: its IMU file holds only the header, so every run of it fails.
cp -r "$work/takeoff" "$work/damaged"
head -n 1 "$work/takeoff/mav0/imu0/data.csv" > "$work/damaged/mav0/imu0/data.csv"

status=0
"$hvio" -q compare --dataset "$work/takeoff" --dataset "$work/damaged" \
  --config configs/baseline.yaml --config configs/paper.yaml --jobs 2 --out "$work/compare" \
  --caption 'Baseline and paper on a 12\,s take-off' --label tab:test >/dev/null || status=$?
[ $status -eq 1 ] || fail "hvio compare with two failing runs exited $status, not 1"
/usr/bin/python3 scripts/check_report.py "$work/compare/report.html" --min-images 3 \
  --screenshot "$artifacts/report_compare.png" --expect "Failed runs" \
  --expect "damaged / paper: failed: hvio run exited with 2: " --expect "no IMU samples" \
  --expect "How it was made" \
  || fail "compare report.html (screenshot in $artifacts)"
/usr/bin/python3 scripts/check_report.py "$work/compare/runs/takeoff__paper/eval/report.html" \
  --min-images 5 --screenshot "$artifacts/report_eval.png" --expect "init window" \
  || fail "eval report.html"

# Every run failed: the report still opens and says so.
status=0
"$hvio" -q compare --dataset "$work/damaged" --config configs/baseline.yaml \
  --out "$work/all_failed" >/dev/null 2>&1 || status=$?
[ $status -eq 1 ] || fail "hvio compare whose runs all fail exited $status, not 1"
/usr/bin/python3 scripts/check_report.py "$work/all_failed/report.html" --no-sort \
  --screenshot "$artifacts/report_all_failed.png" --expect "every run failed" \
  --expect "damaged / baseline: failed:" || fail "all-failed report.html"

bash scripts/tex_standalone.sh "$work/compare/compare.tex" "$artifacts/compare_tex.pdf" >/dev/null \
  || fail "pdflatex on compare.tex"
grep -q '\\label{tab:test}' "$work/compare/compare.tex" || fail "compare.tex has not the label"
echo "test_reports: compare and eval report.html checked in Chromium, compare.tex compiled;" \
  "screenshots and PDF in $artifacts"
