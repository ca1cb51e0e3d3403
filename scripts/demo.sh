#!/usr/bin/env bash
# The main job: build hvio, then simulate a take-off, run the paper and baseline systems on it,
# evaluate and print the comparison table. Extra arguments go to `hvio demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/hvio demo "$@"
