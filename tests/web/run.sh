#!/usr/bin/env bash
# The viewer's browser tests: tests/web/run.sh BUILD_DIR. Installs puppeteer-core from the
# lockfile the first time (npm ci), then runs viewer.test.mjs against BUILD_DIR/apps/ffr in
# Debian's Chromium (scripts/install-deps.sh --browser installs it).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:?usage: tests/web/run.sh BUILD_DIR}
chromium=${CHROMIUM:-/usr/bin/chromium}
if [[ ! -x $chromium ]]; then
  echo "error: $chromium is missing (scripts/install-deps.sh --browser installs it)" >&2
  exit 2
fi
if [[ ! -d $here/node_modules/puppeteer-core ]] || [[ $here/package-lock.json -nt $here/node_modules/.package-lock.json ]]; then
  (cd "$here" && npm ci --no-audit --no-fund --loglevel=error)
fi
FFR_BIN=$(cd "$build" && pwd)/apps/ffr CHROMIUM=$chromium node --test --test-reporter=spec "$here/viewer.test.mjs"
