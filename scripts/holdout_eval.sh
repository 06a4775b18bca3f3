#!/usr/bin/env bash
# A controller on the held-out benchmark (data/tasks/holdout): 20 deterministic episodes per
# pair at evaluation seed 1000, one result folder per pair under OUT, for
# scripts/holdout_report.py. Finished pairs are kept, so an interrupted run continues.
#
#   scripts/holdout_eval.sh runs/generalist/n20/runs/appo-random-s1 runs/generalist/holdout/s1
#   scripts/holdout_eval.sh greedy runs/holdout-greedy
set -euo pipefail
cd "$(dirname "$0")/.."
ffr=${FFR:-build/apps/ffr}
controller=${1:?usage: holdout_eval.sh POLICY|greedy OUT}
out=${2:?usage: holdout_eval.sh POLICY|greedy OUT}
[[ -x $ffr ]] || { echo "error: $ffr is not built (run scripts/build.sh)" >&2; exit 2; }
folder=data/tasks/holdout
pairs=$(python3 -c "import json; print(len(json.load(open('$folder/holdout.json'))['pairs']))")
for k in $(seq -f %02g 0 $((pairs - 1))); do
  [[ -f $out/$k/summary.json ]] && continue
  task=$folder/$k-start.json:$folder/$k-target.json
  if [[ $controller == greedy ]]; then
    "$ffr" rollout --task "$task" --controller greedy --episodes 20 --seed 1000 --out "$out/$k" --overwrite >/dev/null
  else
    "$ffr" eval --policy "$controller" --task "$task" --episodes 20 --seed 1000 --deterministic --out "$out/$k" \
      --overwrite >/dev/null
  fi
done
echo "holdout_eval: $pairs pairs in $out"
