#!/usr/bin/env bash
# ffr's trainer against a PyTorch script on ffr's own environment (docs/benchmarks.md):
# `ffr train --algo ippo1` and python/examples/ppo_torch.py learn the same task from
# scratch with the same worlds, batch, epochs and network, one thread each, one after the
# other on the same core. Per run it writes the agent-steps/s of the training loop, the
# process's wall time, and the agent-steps and seconds to a training MC >= 80 (the mean
# over the last 32 finished episodes, for both). The rate is also given over the first
# 500k agent-steps and from 1M on: once the modules build the shape, episodes end early,
# and an iteration of ffr holds fewer samples.
#
#   scripts/vs_torch.sh [CSV]        (default CSV: docs/data/vs_torch.csv)
#   MODULES="6 12" SEEDS="1 2 3" STEPS=2000000 CORE=0 TASK=r2t scripts/vs_torch.sh
#
# Both learn without the recipe's costs (reward.c_c, c_b and c_a = 0) and without a base controller, as the
# script does: 16 worlds, a batch of 16 worlds x 300 steps (T_max) per iteration,
# minibatches of 2048, 4 epochs, two tanh layers of 64 for the actor and the critic.
# The runs go to runs/vs_torch/ and are made again every time.
set -euo pipefail
cd "$(dirname "$0")/.."

csv=${1:-docs/data/vs_torch.csv}
ffr=${FFR:-build/apps/ffr}
modules=${MODULES:-"6 12"}
seeds=${SEEDS:-"1 2 3"}
steps=${STEPS:-2000000}
core=${CORE:-0}
task=${TASK:-r2t}
python=${PYTHON:-/usr/bin/python3}

[[ -x $ffr ]] || { echo "error: $ffr is not built (run scripts/build.sh)" >&2; exit 2; }
[[ -d build/python/ffr ]] ||
  { echo "error: the Python binding is not built in build/python (run scripts/build.sh)" >&2; exit 2; }
mkdir -p "$(dirname "$csv")" runs/vs_torch
# One BLAS thread each: OpenBLAS would otherwise start a thread per core in the script.
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
tmp="$csv.tmp.$$"
trap 'rm -f "$tmp"' EXIT
echo "trainer,task,modules,seed,agent_steps,loop_seconds,agent_steps_per_s,first_500k_per_s,after_1m_per_s,process_seconds,steps_to_mc80,seconds_to_mc80,final_mc,final_cr" >"$tmp"
for n in $modules; do
  for seed in $seeds; do
    run="runs/vs_torch/ffr-n$n-s$seed"
    start=$EPOCHREALTIME
    taskset -c "$core" "$ffr" train --algo ippo1 --base none --task "$task" --modules "$n" --seed "$seed" \
      --steps "$steps" --set reward.c_c=0 --set reward.c_b=0 --set reward.c_a=0 --set learn.worlds=16 --set learn.env_threads=1 \
      --set learn.torch_threads=1 --set learn.minibatch=2048 --set learn.epochs=4 --set learn.hidden=64 \
      --set learn.layers=2 --out "$run" --overwrite >/dev/null
    ffr_seconds=$(awk "BEGIN { print $EPOCHREALTIME - $start }")
    log="runs/vs_torch/torch-n$n-s$seed.csv"
    start=$EPOCHREALTIME
    PYTHONPATH=build/python taskset -c "$core" "$python" python/examples/ppo_torch.py --task "$task" --modules "$n" \
      --seed "$seed" --worlds 16 --threads 1 --torch-threads 1 --rollout-steps 300 --minibatch 2048 --epochs 4 \
      --hidden 64 --total-steps "$steps" --time-limit 100000 --target-mc 0 --log "$log" >/dev/null
    torch_seconds=$(awk "BEGIN { print $EPOCHREALTIME - $start }")
    "$python" - "$run/metrics.csv" "$log" "$task,$n,$seed" "$ffr_seconds" "$torch_seconds" >>"$tmp" <<'PY'
import csv, sys

def first_at(rows, mc_of, steps_key, seconds_key):
    for k, row in enumerate(rows):
        mc = mc_of(rows, k)
        if mc is not None and mc >= 80:
            return int(float(row[steps_key])), float(row[seconds_key])
    return "", ""

# ffr: every iteration ends one episode per world (16), so two rows are the last 32 episodes.
ffr = list(csv.DictReader(open(sys.argv[1])))
ffr_mc = lambda rows, k: (float(rows[k]["MC"]) + float(rows[k - 1]["MC"])) / 2 if k >= 1 else None
# The script's MC is already the mean over its last 32 finished episodes, once it has 32.
torch_rows = list(csv.DictReader(open(sys.argv[2])))
torch_mc = lambda rows, k: float(rows[k]["MC"]) if int(rows[k]["episodes"]) >= 32 else None
def rate_between(rows, low, high, steps_key, seconds_key):
    """Agent-steps per second over the iterations that end within [low, high] agent-steps."""
    steps = seconds = 0.0
    before = (0.0, 0.0)
    for row in rows:
        now = (float(row[steps_key]), float(row[seconds_key]))
        if before[0] >= low and now[0] <= high:
            steps, seconds = steps + now[0] - before[0], seconds + now[1] - before[1]
        before = now
    return f"{steps / seconds:.0f}" if seconds > 0 else ""

for name, rows, mc, steps_key, seconds_key, process in (
        ("ffr", ffr, ffr_mc, "agent_steps", "wall_seconds", sys.argv[4]),
        ("pytorch", torch_rows, torch_mc, "agent_steps", "seconds", sys.argv[5])):
    last = rows[-1]
    steps, seconds = int(float(last[steps_key])), float(last[seconds_key])
    to_steps, to_seconds = first_at(rows, mc, steps_key, seconds_key)
    to_seconds = f"{to_seconds:.2f}" if to_seconds != "" else ""
    final_mc = mc(rows, len(rows) - 1)
    final_cr = (float(last["CR"]) + float(rows[-2]["CR"])) / 2 if name == "ffr" else float(last["CR"])
    phases = (f"{rate_between(rows, 0, 500e3, steps_key, seconds_key)},"
              f"{rate_between(rows, 1e6, float('inf'), steps_key, seconds_key)}")
    print(f"{name},{sys.argv[3]},{steps},{seconds:.2f},{steps / seconds:.0f},{phases},{float(process):.2f},"
          f"{to_steps},{to_seconds},{final_mc:.1f},{final_cr:.1f}")
PY
    tail -2 "$tmp"
  done
done
mv "$tmp" "$csv"
