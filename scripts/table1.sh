#!/usr/bin/env bash
# Table 1 under the default settings (docs/results.md): every method on every task with
# seeds 1..SEEDS, greedy and the planner beside them, at each module count of MODULES,
# shared among RANKS MPI ranks (ffr compare --train-missing). Finished runs and evaluations
# are reused, so an interrupted table continues where it stopped. Each count's table.csv is
# copied to docs/data/table1/n<N>.csv as soon as it is finished.
#
#   scripts/table1.sh                          (N = 12 and 20, seeds 1-3, 2 ranks)
#   MODULES="12" SEEDS=1 RANKS=1 scripts/table1.sh
#   TABLE_NAME=scratch COMPARE_ARGS="--config data/configs/bounce.json --set learn.base=none" scripts/table1.sh
#                                              (the table before residual control: from scratch,
#                                               no conflict cost, as the paper trains)
#
# Extra `ffr compare` arguments can be given in COMPARE_ARGS; a variant of the table (say
# one method with another setting) then needs its own TABLE_NAME, which names its runs'
# folder runs/table1/n<N>-<name> and its CSV docs/data/table1/n<N>-<name>.csv.
# SEED_LIST (comma-separated) replaces 1..SEEDS, e.g. the tuning seeds 11,12,13; CSV_DIR
# replaces docs/data/table1 (the controller study writes docs/data/controller).
set -euo pipefail
cd "$(dirname "$0")/.."

ffr=${FFR:-build/apps/ffr}
out=${TABLE_OUT:-runs/table1}
modules_list=${MODULES:-"12 20"}
seeds=${SEEDS:-3}
ranks=${RANKS:-2}
methods=${METHODS:-appo,ippo1,ippo2,mfppo,copo}
read -r -a compare_args <<<"${COMPARE_ARGS:-}"
suffix=${TABLE_NAME:+-$TABLE_NAME}

[[ -x $ffr ]] || { echo "error: $ffr is not built (run scripts/build.sh)" >&2; exit 2; }
source scripts/mpi_launch.sh "$ranks"
seed_list=${SEED_LIST:-$(seq -s, 1 "$seeds")}
csv_dir=${CSV_DIR:-docs/data/table1}

mkdir -p "$csv_dir"
for modules in $modules_list; do
  start=$(date +%s)
  # One environment thread per run: the ranks already keep the cores busy.
  "${launch[@]}" "$ffr" compare --task r2t,r2a,r2phi --modules "$modules" --methods "$methods" --seeds "$seed_list" \
    --train-missing --set learn.env_threads=1 --policies "$out/n$modules$suffix/runs" --out "$out/n$modules$suffix" "${compare_args[@]}"
  cp "$out/n$modules$suffix/table.csv" "$csv_dir/n$modules$suffix.csv"
  echo "table1: N = $modules$suffix done in $(( $(date +%s) - start )) s -> $csv_dir/n$modules$suffix.csv"
done
