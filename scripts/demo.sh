#!/usr/bin/env bash
# The main job on the defaults shipped in data/: installs what is missing, builds, and
# evaluates the pretrained APPO policy for r2t (10 episodes, deterministic), writing
# metrics, episode records, film strips and GIFs to runs/demo, and printing the greedy
# controller's figures on the same episodes beside the policy's.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
"$root/build/apps/ffr" eval --policy "$root/data/policies/appo-r2t" \
  --config "$root/data/configs/default.json" --task r2t --episodes 10 --seed 1 --deterministic --render --beside greedy \
  --overwrite --out "$root/runs/demo"
