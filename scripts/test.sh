#!/usr/bin/env bash
# Installs what is missing, builds (warnings are errors), and runs the whole test suite: the
# C++ tests, the Python binding's tests, the episode viewer's tests in Chromium (tests/web),
# then a short smoke of every fuzz target (docs/reliability.md has the long runs).
#   FFR_SANITIZE=1       builds and tests with AddressSanitizer and UBSan instead, in build-sanitize/;
#   FFR_SANITIZE=thread  builds with ThreadSanitizer in build-tsan/ and runs the tests that use
#                        threads: the thread pool, BatchEnv and training.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" --browser
sanitize=${FFR_SANITIZE:-0}
case "$sanitize" in
  0)
    "$root/scripts/build.sh" "$root/build"
    ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)"
    # The Python binding's tests, on Debian's interpreter (docs/python.md).
    PYTHONPATH="$root/build/python" FFR_SOURCE_DIR="$root" /usr/bin/python3 -m pytest -q -p no:cacheprovider \
      "$root/python/tests"
    "$root/tests/web/run.sh" "$root/build"
    "$root/scripts/fuzz.sh" all "${FFR_FUZZ_SECONDS:-20}"
    ;;
  1)
    "$root/scripts/build.sh" "$root/build-sanitize" -DFFR_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DFFR_BUILD_BENCH=OFF
    ctest --test-dir "$root/build-sanitize" --output-on-failure -j "$(nproc)"
    ;;
  thread)
    build="$root/build-tsan"
    cmake -S "$root" -B "$build" -DFFR_WERROR=ON -DFFR_SANITIZE=thread -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DFFR_BUILD_BENCH=OFF >/dev/null
    cmake --build "$build" -j "$(nproc)" --target ffr test_thread_pool test_batch_env test_learn_train test_reliability
    # halt_on_error: a race fails its test. The suppressions are for third-party code only.
    TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$root/tests/tsan.supp" \
      ctest --test-dir "$build" --output-on-failure -j "$(nproc)" \
      -R '^(ThreadPool|BatchEnv|Training)\.|^Reliability\.TrainingIsTheSameOnOneAndTwoEnvironmentThreads$'
    ;;
  *)
    echo "error: FFR_SANITIZE='$sanitize' is not 0, 1 or thread" >&2
    exit 2
    ;;
esac
