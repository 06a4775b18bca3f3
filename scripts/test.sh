#!/usr/bin/env bash
# Installs what is missing, builds (warnings are errors), and runs the whole test suite.
# FFR_SANITIZE=1 builds and tests with AddressSanitizer and UBSan instead.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
build="$root/build"
extra=(-DFFR_WERROR=ON)
if [ "${FFR_SANITIZE:-0}" = 1 ]; then
  build="$root/build-sanitize"
  extra+=(-DFFR_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFFR_BUILD_BENCH=OFF)
fi
"$root/scripts/build.sh" "$build" "${extra[@]}"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
# A short smoke of every fuzz target (docs/reliability.md has the long runs).
if [ "${FFR_SANITIZE:-0}" != 1 ]; then
  "$root/scripts/fuzz.sh" all "${FFR_FUZZ_SECONDS:-20}"
fi
