#!/usr/bin/env bash
# Installs missing dependencies, configures (Release) and builds hvio into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f build/CMakeCache.txt ] || cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "${HVIO_JOBS:-2}"
