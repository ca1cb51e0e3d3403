#!/usr/bin/env bash
# Installs the Debian 12 packages hvio needs (DESIGN §2), only those that are missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libopencv-dev libeigen3-dev libceres-dev libcli11-dev libyaml-cpp-dev libspdlog-dev
  libgeographiclib-dev libgtest-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy
)

# --scale-out: also what scripts/test_scale_out.sh needs (a one-node Slurm cluster, GNU parallel);
# --reports: what scripts/test_reports.sh needs (headless Chromium, pdflatex with booktabs);
# --fuzz: what scripts/fuzz.sh needs (clang with libFuzzer and the sanitizers' runtime).
case "${1:-}" in
  "") ;;
  --scale-out) packages+=(slurm-wlm munge parallel) ;;
  --reports) packages+=(chromium texlive-latex-recommended) ;;
  --fuzz) packages+=(clang libclang-rt-14-dev) ;;
  *)
    echo "install_deps.sh: unknown argument '$1' (usage: install_deps.sh [--scale-out|--reports|--fuzz])" >&2
    exit 2
    ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install_deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
