#!/usr/bin/env bash
# The main job on the defaults shipped in data/: installs what is missing, builds, runs
# the scripted greedy controller on r2t and writes metrics and pictures to runs/demo.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
ffr="$root/build/apps/ffr"
out="$root/runs/demo"
"$ffr" rollout --config "$root/data/configs/default.json" --task r2t --controller greedy \
  --episodes 10 --seed 1 --out "$out"
"$ffr" render --episode "$out/episodes/episode_000.json" --out "$out/episode_000.png" \
  --gif "$out/episode_000.gif"
