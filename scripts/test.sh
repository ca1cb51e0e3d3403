#!/usr/bin/env bash
# Builds hvio and runs its tests with ctest: every test, or with --quick only those labelled
# `unit` (no simulated flight; about a minute).
#   scripts/test.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
labels=()
case "${1:-}" in
  "") ;;
  --quick) labels=(-L unit) ;;
  *)
    echo "test.sh: unknown argument '$1' (usage: scripts/test.sh [--quick])" >&2
    exit 2
    ;;
esac
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "${HVIO_JOBS:-2}" "${labels[@]}"
