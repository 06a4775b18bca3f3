#!/usr/bin/env python3
"""Is APPO's learned alpha personal? Each module's final alpha over several training runs.

The runs are APPO runs of one task, one per seed. For each module index it prints the
mean alpha over the runs, and it asks whether the runs agree on which modules get the larger
alpha: Kendall's W (the concordance of the runs' rankings of the modules; 0 when the rankings
are unrelated, 1 when they are identical), with a permutation p-value (each run's ranking
shuffled on its own, 10,000 times, a fixed seed). A personal alpha that follows a module's
role in the task shows as a W well above what shuffled rankings give; alphas that differ
only by noise give a p-value near uniform. Beside it, each module's distance from its start
to its goal as `ffr task show --json` assigns them (the nominal task, before jitter), and the rank
correlation of the mean alpha with that distance.

    scripts/alpha_report.py RUN_DIR RUN_DIR [...]

Needs the Python binding (the `ffr` package built in build/python) and the ffr binary
($FFR, default build/apps/ffr).
"""
import json
import os
import subprocess
import sys

import numpy as np


def ranks(values):
    """Ranks 1..n of `values` (ties broken by order: alphas are continuous)."""
    order = np.argsort(values, kind="stable")
    r = np.empty(len(values))
    r[order] = np.arange(1, len(values) + 1)
    return r


def kendall_w(rankings):
    """Kendall's W of rankings shaped (..., m, n): m rankings of the same n items."""
    m, n = rankings.shape[-2:]
    totals = rankings.sum(axis=-2)
    spread = ((totals - totals.mean(axis=-1, keepdims=True)) ** 2).sum(axis=-1)
    return 12 * spread / (m * m * (n ** 3 - n))


def permutation_p(rankings, permutations=10000, seed=0):
    """The share of independently shuffled rankings whose W is at least the observed one."""
    shuffled = np.random.default_rng(seed).permuted(np.tile(rankings, (permutations, 1, 1)), axis=2)
    at_least = np.count_nonzero(kendall_w(shuffled) >= kendall_w(rankings) - 1e-12)
    return (at_least + 1) / (permutations + 1)


def distances(task, modules):
    """Each module's start-to-goal distance, from `ffr task show --json`."""
    binary = os.environ.get("FFR", "build/apps/ffr")
    shown = subprocess.run([binary, "task", "show", "--task", task, "--modules", str(modules), "--json"],
                           capture_output=True, text=True, check=False)
    if shown.returncode != 0:
        sys.exit(f"error: `{binary} task show --task {task}` failed: {shown.stderr.strip()}")
    # Rounded so that distances equal by the shape's symmetry rank as ties, not by rounding noise.
    return np.array([round(m["distance"], 9) for m in json.loads(shown.stdout)["modules"]])


def load(run, ffr):
    try:
        policy = ffr.load_policy(run)
    except (OSError, ValueError) as e:
        sys.exit(f"error: {e}")
    if policy.algorithm != "appo":
        sys.exit(f"error: '{run}' is a {policy.algorithm} policy, not APPO's")
    return policy


def main(runs):
    if len(runs) < 2:
        sys.exit(__doc__.strip())
    try:
        import ffr
    except ImportError:
        sys.exit("error: the ffr Python package is not importable (build it and set PYTHONPATH=build/python)")
    policies = [load(run, ffr) for run in runs]
    tasks = {policy.task for policy in policies}
    if len({policy.trained_modules for policy in policies}) != 1:
        sys.exit("error: the runs have different module counts")
    alphas = np.array([policy.coordination for policy in policies], dtype=float)
    if len(tasks) != 1:
        sys.exit(f"error: the runs were trained on different tasks: {', '.join(sorted(tasks))}")
    rankings = np.array([ranks(a) for a in alphas])
    w, p = kendall_w(rankings), permutation_p(rankings)
    print("| module | " + " | ".join(str(i) for i in range(alphas.shape[1])) + " |")
    print("|---|" + "---|" * alphas.shape[1])
    print("| mean α | " + " | ".join(f"{v:.3f}" for v in alphas.mean(axis=0)) + " |")
    travel = distances(tasks.pop(), alphas.shape[1])
    print("| distance | " + " | ".join(f"{v:.2f}" for v in travel) + " |")
    correlation = np.corrcoef(ranks(alphas.mean(axis=0)), ranks(travel))[0, 1]
    print(f"\nrank correlation of mean α with distance {correlation:+.2f}")
    print(f"{len(runs)} runs; mean α {alphas.mean():.3f}; spread over modules within a run (standard deviation, "
          f"mean over runs) {alphas.std(axis=1).mean():.3f}; Kendall's W {w:.3f}, permutation p {p:.4f}")


if __name__ == "__main__":
    main(sys.argv[1:])
