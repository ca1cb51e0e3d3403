#!/usr/bin/env bash
# Builds the libFuzzer targets of the readers of user files (clang, ASan + UBSan; tests/fuzz) in
# build-fuzz/ and runs each for SECONDS (default 30) from its corpus in tests/fuzz/corpus. An
# input that crashes, trips a sanitizer, hangs (10 s) or throws anything but an InputError fails
# the run; its reproducer is in build-fuzz/findings/TARGET/.
#   scripts/fuzz.sh [SECONDS [TARGET...]]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
if ! [[ $seconds =~ ^[1-9][0-9]*$ ]]; then
  echo "fuzz.sh: SECONDS must be a positive whole number, not '$seconds'" >&2
  exit 2
fi
[ $# -gt 0 ] && shift
all=(fuzz_asl_csv fuzz_sensor_yaml fuzz_config fuzz_tum fuzz_nmea)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
for t in "${targets[@]}"; do
  if [ ! -d "tests/fuzz/corpus/$t" ]; then
    echo "fuzz.sh: unknown target '$t' (one of ${all[*]})" >&2
    exit 2
  fi
done
bash scripts/install_deps.sh --fuzz
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DHVIO_FUZZ=ON -DHVIO_SANITIZE=address,undefined -DHVIO_BUILD_TESTS=OFF \
  -DHVIO_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
cmake --build build-fuzz -j "${HVIO_JOBS:-2}" --target fuzz_targets
for t in "${targets[@]}"; do
  # New inputs go to build-fuzz/corpus/TARGET; the committed corpus is only read.
  rm -rf "build-fuzz/corpus/$t" "build-fuzz/findings/$t"
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/findings/$t"
  log=build-fuzz/fuzz-$t.log
  if ! "build-fuzz/tests/fuzz/$t" -max_total_time="$seconds" -timeout=10 -max_len=16384 \
    -rss_limit_mb=2048 -artifact_prefix="build-fuzz/findings/$t/" "build-fuzz/corpus/$t" \
    "tests/fuzz/corpus/$t" 2>"$log"; then
    tail -40 "$log" >&2
    echo "fuzz.sh: $t found an input that fails: build-fuzz/findings/$t/ (log $log)" >&2
    exit 1
  fi
  echo "fuzz.sh: $t: $(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1)"
done
