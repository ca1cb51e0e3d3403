#!/usr/bin/env bash
# Fails if a module includes a header of a module it may not depend on (DESIGN §1):
# core <- io <- frontend, imu <- init <- backend <- estimator; sim and eval on core and io only;
# apps on any. Checks every project include ("module/header.h") under lib/, eval/ and apps/.
#   scripts/check_layering.sh [ROOT]    (default: this checkout)
set -euo pipefail
root=${1:-"$(dirname "$0")/.."}
declare -A allowed=(
  [core]="core"
  [io]="core io"
  [frontend]="core io frontend"
  [imu]="core io imu"
  [init]="core io frontend imu init"
  [backend]="core io frontend imu init backend"
  [estimator]="core io frontend imu init backend estimator"
  [sim]="core io sim"
  [eval]="core io eval"
)
violations=0
check() {  # module dir
  local module=$1 dir=$2 file line included
  while IFS=: read -r file line included; do
    if [[ " ${allowed[$module]} " != *" $included "* ]]; then
      echo "check_layering: ${file#"$root"/}:$line: $module includes $included/" >&2
      violations=$((violations + 1))
    fi
  done < <(grep -rnoE --include='*.h' --include='*.cpp' '^#include "[a-z_]+/' "$dir" |
    sed -E 's/#include "([a-z_]+)\/$/\1/')
}
for module in core io frontend imu init backend estimator sim; do
  [ -d "$root/lib/$module" ] && check "$module" "$root/lib/$module"
done
[ -d "$root/eval" ] && check eval "$root/eval"
if [ "$violations" -gt 0 ]; then
  echo "check_layering: $violations include(s) against the layering" >&2
  exit 1
fi
echo "check_layering: clean"
