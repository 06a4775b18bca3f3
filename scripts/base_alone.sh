#!/usr/bin/env bash
# A residual policy's tuned greedy base alone, beside greedy on the same episodes: an untrained
# residual policy (one iteration with the actor frozen, learn.critic_warmup = 1, so its
# correction is still zero and it acts as the tuned law exactly) evaluated deterministically.
# Writes one CSV row per task for greedy, then one per task and tuning (docs/results.md,
# rounds 13-17, look at bases this way before a rule is written).
#
#   scripts/base_alone.sh OUT.csv SEED N TASKS "LABEL|SETTINGS" ...
#   scripts/base_alone.sh runs/base.csv 2000 32 r2t,r2a,r2phi "g = 3|--set learn.base_approach_gain=3"
#
# Runs and evaluations go to runs/base-alone/; an untrained policy already there is reused.
set -euo pipefail
cd "$(dirname "$0")/.."

[[ $# -ge 5 ]] || { echo "usage: $0 OUT.csv SEED N TASKS \"LABEL|SETTINGS\" ..." >&2; exit 2; }
out=$1 seed=$2 modules=$3 tasks=$4
shift 4
ffr=${FFR:-build/apps/ffr}
[[ -x $ffr ]] || { echo "error: $ffr is not built (run scripts/build.sh)" >&2; exit 2; }
work=runs/base-alone
mkdir -p "$work" "$(dirname "$out")"

row() {  # task label summary.json
  python3 - "$1" "$2" "$3" "$modules" "$seed" <<'EOF'
import json, sys
task, label, path, modules, seed = sys.argv[1:]
s = json.load(open(path))
print(",".join([task, modules, label, "20", seed] + ["%.2f" % s[k][q] for k in ("MC", "AT", "CR") for q in ("mean", "sem")]))
EOF
}

echo "task,modules,controller,episodes,eval_seed,MC,MC_sem,AT,AT_sem,CR,CR_sem" >"$out.tmp"
IFS=, read -r -a task_list <<<"$tasks"
for task in "${task_list[@]}"; do
  "$ffr" rollout --controller greedy --task "$task" --modules "$modules" --episodes 20 --seed "$seed" \
    --out "$work/greedy-n$modules-$task-s$seed" --overwrite >/dev/null
  row "$task" greedy "$work/greedy-n$modules-$task-s$seed/summary.json" >>"$out.tmp"
  for tuning in "$@"; do
    label=${tuning%%|*}
    read -r -a settings <<<"${tuning#*|}"
    run=$work/n$modules-$task-$(echo "$label" | tr -c 'a-zA-Z0-9.\n' '_')
    [[ -f $run/checkpoint.pt ]] || "$ffr" train --task "$task" --modules "$modules" --steps 1 "${settings[@]}" \
      --set learn.critic_warmup=1 --out "$run" --overwrite >/dev/null
    "$ffr" eval --policy "$run" --task "$task" --modules "$modules" --episodes 20 --seed "$seed" --deterministic \
      --out "$run/eval-$seed" --overwrite >/dev/null
    row "$task" "base $label (untrained residual policy)" "$run/eval-$seed/summary.json" >>"$out.tmp"
  done
done
mv "$out.tmp" "$out"
echo "wrote $out"
