#!/usr/bin/env bash
# libFuzzer on one of ffr's input readers, or on all of them (docs/reliability.md):
#
#   scripts/fuzz.sh TARGET SECONDS     TARGET: shape, settings, episode, checkpoint, dataset, a comma list or all
#
# Builds build-fuzz/ with clang, ASan and UBSan (only what the targets need), then runs each
# target for SECONDS on its seed corpus, tests/fuzz/corpus/TARGET. Inputs the fuzzer finds
# go to build-fuzz/corpus/TARGET, not into the repository. A crash is saved in
# build-fuzz/findings/TARGET/ and fails the script; once fixed, add it to the seed corpus
# as a regression input. FUZZ_SEED (default 1) fixes libFuzzer's random choices;
# FUZZ_RUNS stops each target after that many executions (SECONDS 0: no time limit).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
all=(shape settings episode checkpoint dataset)
if [[ $# -ne 2 || ! $2 =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS   (TARGET: ${all[*]} or all)" >&2
  exit 2
fi
if [[ $1 == all ]]; then
  targets=("${all[@]}")
else
  IFS=, read -r -a targets <<<"$1"
  for target in "${targets[@]}"; do
    if [[ " ${all[*]} " != *" $target "* ]]; then
      echo "error: unknown fuzz target '$target' (known: ${all[*]} or all)" >&2
      exit 2
    fi
  done
fi
seconds=$2
build="$root/build-fuzz"

if ! command -v clang++-14 >/dev/null; then
  echo "error: clang++-14 is not installed (scripts/install-deps.sh installs it)" >&2
  exit 2
fi
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFFR_FUZZ=ON \
  -DFFR_BUILD_TESTS=OFF -DFFR_BUILD_BENCH=OFF -DFFR_MPI=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

for target in "${targets[@]}"; do
  mkdir -p "$build/corpus/$target" "$build/findings/$target"
  # The checkpoint and dataset readers fork a child and read each input twice, and a
  # malformed size makes them allocate up to their budget: seconds on a loaded machine.
  # They fork, and with libFuzzer's RSS thread running the forked reader sometimes never
  # finished (4 of 30 starts with the empty input first; 0 of 14 without the thread): most likely
  # the thread held a sanitizer allocator lock at the fork. So no RSS thread for them;
  # malloc_limit_mb caps the parent's allocations instead, and RLIMIT_DATA the child's.
  case "$target" in
    checkpoint | dataset) timeout=60 memory="-rss_limit_mb=0 -malloc_limit_mb=4096" ;;
    *) timeout=10 memory="-rss_limit_mb=4096" ;;
  esac
  echo "fuzz: $target for $seconds s"
  # libtorch and fontconfig keep process-wide allocations until exit; nothing of ours.
  LSAN_OPTIONS="suppressions=$root/tests/lsan.supp" \
    "$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -runs="${FUZZ_RUNS:--1}" -seed="${FUZZ_SEED:-1}" -timeout="$timeout" $memory \
    -print_final_stats=1 -artifact_prefix="$build/findings/$target/" \
    "$build/corpus/$target" "$root/tests/fuzz/corpus/$target" 2>"$build/findings/$target.log" ||
    { tail -40 "$build/findings/$target.log" >&2; echo "fuzz: $target FOUND A CRASH (see $build/findings/$target/)" >&2; exit 1; }
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$build/findings/$target.log" | tail -2
done
