#!/usr/bin/env bash
# The dilemma study (docs/results-history.md): for each consequence preset of data/configs/ and
# each task, an alpha sweep over fixed alpha in {-1, -0.5, 0, 0.5, 1} with learned APPO,
# greedy and the planner beside it, seeds 1..SEEDS, shared among RANKS MPI ranks. Finished
# runs and evaluations are reused, so an interrupted study continues where it stopped.
# Each cell's sweep.csv is copied to docs/data/study/<preset>-<task>-n<N>.csv as soon as
# the cell is finished, with one row per training run in <cell>-runs.csv.
#
#   scripts/study.sh [PRESET ...]              (default: every preset in data/configs/)
#   TASKS="r2t r2phi" MODULES=12 SEEDS=3 RANKS=2 scripts/study.sh impact paper
#   SEEDS=8 ALPHAS=0,0.5,1 LEARNED=0 TAG=seeds8 scripts/study.sh bounce
#
# LEARNED=0 leaves out the learned APPO row; TAG names a cell <preset>-<task>-n<N>-<TAG>, so
# a larger grid does not overwrite the committed one. Extra `ffr sweep-alpha` arguments can
# be given in SWEEP_ARGS.
set -euo pipefail
cd "$(dirname "$0")/.."

ffr=${FFR:-build/apps/ffr}
out=${STUDY_OUT:-runs/study}
tasks=${TASKS:-"r2t r2phi"}
modules=${MODULES:-12}
seeds=${SEEDS:-3}
ranks=${RANKS:-2}
alphas=${ALPHAS:--1,-0.5,0,0.5,1}
learned=${LEARNED:-1}
tag=${TAG:+-$TAG}
read -r -a sweep_args <<<"${SWEEP_ARGS:-}"

presets=("$@")
if [[ ${#presets[@]} -eq 0 ]]; then
  for file in data/configs/*.json; do
    name=$(basename "$file" .json)
    [[ $name == default ]] || presets+=("$name")
  done
fi

[[ -x $ffr ]] || { echo "error: $ffr is not built (run scripts/build.sh)" >&2; exit 2; }
for preset in "${presets[@]}"; do
  [[ -f data/configs/$preset.json ]] || { echo "error: no preset data/configs/$preset.json" >&2; exit 2; }
done

source scripts/mpi_launch.sh "$ranks"
learned_arg=()
[[ $learned == 0 ]] || learned_arg=(--learned)

mkdir -p docs/data/study
for preset in "${presets[@]}"; do
  for task in $tasks; do
    cell="$preset-$task-n$modules$tag"
    start=$(date +%s)
    # One environment thread per run: the ranks already keep the cores busy. The study's
    # policies learn from scratch (learn.base = none), as they did before residual control.
    "${launch[@]}" "$ffr" sweep-alpha --config "data/configs/$preset.json" --task "$task" --modules "$modules" \
      --alphas "$alphas" --seeds "$seeds" "${learned_arg[@]}" --set learn.env_threads=1 --set learn.base=none \
      --out "$out/$cell" "${sweep_args[@]}"
    cp "$out/$cell/sweep.csv" "docs/data/study/$cell.csv"
    python3 scripts/study_runs.py "$out/$cell" > "docs/data/study/$cell-runs.csv"
    echo "study: $cell done in $(( $(date +%s) - start )) s -> docs/data/study/$cell.csv"
  done
done
