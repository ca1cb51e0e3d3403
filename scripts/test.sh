#!/usr/bin/env bash
# Builds hvio and runs every test (unit and end-to-end) with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "${HVIO_JOBS:-2}"
