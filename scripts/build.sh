#!/usr/bin/env bash
# Configures and builds ffr. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# Options not given keep the build folder's cached values, so scripts/demo.sh and
# scripts/test.sh share one build without rebuilding each other.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
