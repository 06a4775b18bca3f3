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
mkdir -p "$out"
for k in $(seq -f %02g 0 $((pairs - 1))); do
  [[ -f $out/$k/summary.json ]] && continue
  task=$folder/$k-start.json:$folder/$k-target.json
  if [[ $controller == greedy ]]; then
    run=("$ffr" rollout --task "$task" --controller greedy)
  else
    run=("$ffr" eval --policy "$controller" --task "$task" --deterministic)
  fi
  # ffr's own progress lines go to a log, shown only when the pair fails.
  if ! "${run[@]}" --episodes 20 --seed 1000 --out "$out/$k" --overwrite >/dev/null 2>"$out/$k.log"; then
    cat "$out/$k.log" >&2
    echo "holdout_eval: pair $k failed" >&2
    exit 2
  fi
  rm -f "$out/$k.log"
  echo "holdout_eval: pair $((10#$k + 1))/$pairs"
done
echo "holdout_eval: $pairs pairs in $out"
