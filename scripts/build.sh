#!/usr/bin/env bash
# Configures and builds ffr. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# Warnings in project code are errors (FFR_WERROR, as CI builds; a later -DFFR_WERROR=OFF
# overrides it), and each library compiles as a unity build (FFR_UNITY, about half the cold
# build time; FFR_UNITY=OFF scripts/build.sh for file-by-file rebuilds while editing).
# scripts/demo.sh and scripts/test.sh configure build/ alike, so the second of the README's
# two commands reuses the first one's build and rebuilds nothing.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFFR_WERROR=ON -DFFR_UNITY="${FFR_UNITY:-ON}" "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
