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
# A short smoke of the fuzz targets (docs/reliability.md has the long runs). The dataset
# target is left out while libhdf5 crashes on tests/fuzz/crashes/dataset/ (an open finding).
if [ "${FFR_SANITIZE:-0}" != 1 ]; then
  "$root/scripts/fuzz.sh" shape,settings,episode "${FFR_FUZZ_SECONDS:-20}"
fi
