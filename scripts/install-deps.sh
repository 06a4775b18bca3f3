#!/usr/bin/env bash
# Installs the Debian 12 packages ffr needs. Idempotent: when everything is present it
# only checks and returns; otherwise it runs one apt-get update and one install.
#   scripts/install-deps.sh            what building, the demo and the C++/Python tests need
#   scripts/install-deps.sh --browser  that, and Chromium for the viewer's browser tests
#                                      (tests/web; scripts/test.sh asks for it)
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libbox2d-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libnlopt-cxx-dev
  libtorch-dev libopenblas0-pthread
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcairo2-dev libgif-dev
  gnuplot-nox libhdf5-dev libopenmpi-dev openmpi-bin
  clang-14 libclang-rt-14-dev  # the libFuzzer targets (scripts/fuzz.sh)
  pybind11-dev python3-pybind11 python3-numpy python3-pytest  # the Python binding (python/)
  python3-torch python3-venv python3-pip  # its PyTorch example, and pip install ./python
)
case "${1:-}" in
  "") ;;
  # Node.js and npm drive the browser (puppeteer-core, tests/web); Debian's only where the
  # machine has none of its own, which a Debian package would fight with.
  --browser)
    packages+=(chromium)
    command -v npm >/dev/null || packages+=(nodejs npm)
    ;;
  *) echo "usage: scripts/install-deps.sh [--browser]" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = installed ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
