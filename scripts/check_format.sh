#!/usr/bin/env bash
# Fails if any tracked C++ file is not clang-format clean (root .clang-format).
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files -z '*.cpp' '*.h' | xargs -0 clang-format --dry-run -Werror
echo "check_format: clean"
