#!/usr/bin/env bash
# Data-parallel training speed (docs/scaling.md): trains the same run on 1 and on RANKS
# processes of this machine, one environment thread each, at the same total worlds, and
# writes per run its agent-steps/s, the share of its wall time spent in collective calls
# (waiting for the slower rank included) and the payload per iteration.
#
#   scripts/scaling.sh [CSV]        (default CSV: docs/data/scaling/speed.csv)
#   ALGOS="appo ippo1" RANKS=2 STEPS=500000 MODULES=12 WORLDS=16 scripts/scaling.sh
#
# Runs go to runs/scaling/<algo>-np<R>; a finished run is timed again only when removed.
set -euo pipefail
cd "$(dirname "$0")/.."

csv=${1:-docs/data/scaling/speed.csv}
ffr=${FFR:-build/apps/ffr}
algos=${ALGOS:-"appo ippo1"}
ranks=${RANKS:-2}
steps=${STEPS:-500000}
modules=${MODULES:-12}
worlds=${WORLDS:-16}
task=${TASK:-r2t}
seed=${SEED:-1}

[[ -x $ffr ]] || { echo "error: $ffr is not built (run scripts/build.sh)" >&2; exit 2; }
mkdir -p "$(dirname "$csv")" runs/scaling
tmp="$csv.tmp.$$"
trap 'rm -f "$tmp"' EXIT
echo "algo,task,modules,worlds,processes,agent_steps,wall_seconds,agent_steps_per_s,iterations,comm_share,comm_bytes_per_iteration" >"$tmp"
for algo in $algos; do
  for np in 1 "$ranks"; do
    run="runs/scaling/$algo-$task-n$modules-np$np"
    source scripts/mpi_launch.sh "$np"
    if [[ ! -f $run/checkpoint.pt ]]; then
      "${launch[@]}" "$ffr" train --algo "$algo" --task "$task" --modules "$modules" --seed "$seed" --steps "$steps" \
        --set learn.worlds="$worlds" --set learn.env_threads=1 --out "$run" --overwrite
    fi
    python3 - "$run/metrics.csv" "$algo,$task,$modules,$worlds,$np" >>"$tmp" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last = rows[-1]
wall = float(last["wall_seconds"])
steps = int(last["agent_steps"])
comm = sum(float(r["comm_seconds"] or 0) for r in rows)
bytes_ = sum(float(r["comm_bytes"] or 0) for r in rows) / len(rows)
print(f"{sys.argv[2]},{steps},{wall:.2f},{steps / wall:.0f},{len(rows)},{comm / wall:.4f},{bytes_:.0f}")
PY
  done
done
mv "$tmp" "$csv"
cat "$csv"
