#!/usr/bin/env bash
# Trains each method on each task with the default budget, evaluates the final policy
# deterministically and plots the learning curves (MC and CR against agent-steps and
# against wall time) with gnuplot. Finished runs are reused; an interrupted one resumes.
#
#   scripts/learning_curves.sh [OUT]          (default OUT: runs/curves)
#   METHODS="appo ippo1" TASKS=r2t SEEDS="1 2 3" scripts/learning_curves.sh
#
# Extra `ffr train` arguments can be given in TRAIN_ARGS (e.g. "--steps 1000000").
set -euo pipefail
cd "$(dirname "$0")/.."

out=${1:-runs/curves}
ffr=${FFR:-build/apps/ffr}
methods=${METHODS:-"appo ippo1 ippo2 mfppo copo"}
tasks=${TASKS:-"r2t r2a r2phi"}
seeds=${SEEDS:-1}
eval_seed=${EVAL_SEED:-1000}
read -r -a train_args <<<"${TRAIN_ARGS:-}"

[[ -x $ffr ]] || { echo "error: $ffr is not built (run scripts/build.sh)" >&2; exit 2; }
command -v gnuplot >/dev/null || { echo "error: gnuplot is not installed (scripts/install-deps.sh)" >&2; exit 2; }
mkdir -p "$out"

for task in $tasks; do
  for algo in $methods; do
    for seed in $seeds; do
      run="$out/$algo-$task-s$seed"
      evaluation="$run/eval_${task}_seed$eval_seed"
      if [[ -f $evaluation/summary.json ]]; then
        echo "reusing $run"
        continue
      fi
      if [[ -f $run/checkpoint.pt ]]; then
        "$ffr" train --resume "$run"
      else
        "$ffr" train --algo "$algo" --task "$task" --seed "$seed" --out "$run" "${train_args[@]}"
      fi
      "$ffr" eval --policy "$run" --episodes 20 --seed "$eval_seed" --deterministic --overwrite | tee "$run/eval.txt"
    done
  done
done

# One figure per task: MC and CR against agent-steps (top) and wall time (bottom), one
# line per run found for each method (every seed present, not only SEEDS), from each
# run's metrics.csv (training episodes, sampled actions).
for task in $tasks; do
  plot="$out/curves-$task.png"
  {
    echo "set terminal pngcairo size 1400,1000 font 'sans,10'"
    echo "set output '$plot'"
    echo "set datafile separator ','"
    echo "set key bottom right"
    echo "set grid"
    echo "set multiplot layout 2,2 title 'Learning curves on $task (training episodes)'"
    for panel in "agent_steps:MC:agent-steps:MC (%)" "agent_steps:CR:agent-steps:CR (%)" \
                 "wall_seconds:MC:wall time (s):MC (%)" "wall_seconds:CR:wall time (s):CR (%)"; do
      IFS=: read -r x y xlabel ylabel <<<"$panel"
      echo "set xlabel '$xlabel'; set ylabel '$ylabel'; set yrange [0:100]"
      lines=()
      for algo in $methods; do
        for csv in "$out/$algo-$task"-s*/metrics.csv; do
          [[ -f $csv ]] || continue
          run=$(basename "$(dirname "$csv")")
          lines+=("'$csv' using '$x':'$y' with lines title '${run%-"$task"-*} ${run##*-}'")
        done
      done
      (IFS=,; echo "plot ${lines[*]}")
    done
    echo "unset multiplot"
  } | gnuplot
  echo "wrote $plot"
done
