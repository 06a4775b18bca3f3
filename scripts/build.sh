#!/usr/bin/env bash
# Configures and builds ffr. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# CI=true turns warnings into errors.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
werror=OFF
[ "${CI:-}" = true ] && werror=ON
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFFR_WERROR=$werror "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
