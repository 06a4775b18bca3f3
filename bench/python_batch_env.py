"""Stepping ffr.BatchEnv from Python against the C++ BatchEnv benchmark, in one run.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_batch_env.py [build/bench/bench_env]

Both step 64 worlds of 20 modules (rectangle to triangle, no jitter, episodes that do not
end) with random motor commands and link commands on hold, on 1 and 2 threads; the
Python side passes a fresh (64, 20, 3) float32 array per step from a fixed cycle of 64.
"""

import json
import subprocess
import sys
import time

import numpy as np

import ffr

STEADY = {"episode.t_max": 1 << 30, "episode.termination": "fixed", "episode.fixed_steps": 1 << 30,
          "task.jitter": 0.0}


def python_rate(threads, seconds=5.0):
    env = ffr.BatchEnv(task="r2t", worlds=64, modules=20, threads=threads, seed=1, overrides=STEADY)
    env.reset()
    rng = np.random.default_rng(7)
    actions = rng.uniform(-1, 1, size=(64, 64, 20, 3)).astype(np.float32)
    actions[..., 2] = 0.0
    for a in actions[:8]:
        env.step(a)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        env.step(actions[steps % 64])
        steps += 1
    return steps * 64 * 20 / (time.perf_counter() - start)


def cpp_rates(binary):
    out = subprocess.run([binary, "--benchmark_filter=batch_step", "--benchmark_format=json",
                          "--benchmark_min_time=5"], check=True, capture_output=True, text=True).stdout
    return {int(b["name"].split("/")[1]): b["agent_steps/s"] for b in json.loads(out)["benchmarks"]}


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/bench/bench_env"
    cpp = cpp_rates(binary)
    print("| threads | C++ BatchEnv (agent-steps/s) | Python BatchEnv (agent-steps/s) | Python / C++ |")
    print("|---|---|---|---|")
    for threads in (1, 2):
        py = python_rate(threads)
        print(f"| {threads} | {cpp[threads]:,.0f} | {py:,.0f} | {py / cpp[threads]:.2f} |")


if __name__ == "__main__":
    main()
