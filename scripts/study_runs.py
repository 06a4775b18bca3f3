#!/usr/bin/env python3
"""One row per training run of a study cell: its seed, final alpha and test-episode means.

The sweep's CSV pools the test episodes of all seeds; this table keeps each seed apart, so
the spread between seeds can be read beside the pooled SEM (docs/results-history.md).

    scripts/study_runs.py CELL_DIR > docs/data/study/CELL-runs.csv

CELL_DIR is a sweep's output folder (runs/study/<preset>-<task>-n<N>); its runs/ folder
holds one run folder per method and seed, each with evaluation.json and metrics.csv.
"""
import csv
import os
import re
import sys

from report_common import episode_means


def final_row(run):
    with open(os.path.join(run, "metrics.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return rows[-1] if rows else {}


def main(cell):
    runs = os.path.join(cell, "runs")
    if not os.path.isdir(runs):
        sys.exit(f"study_runs: no runs/ folder in '{cell}'")
    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(["run", "policy", "alpha", "seed", "episodes", "MC", "AT", "CR", "alpha_final", "abs_alpha_final"])
    for name in sorted(os.listdir(runs)):
        match = re.fullmatch(r"(fixed-alpha(-?[0-9.]+)|appo)-.+-s([0-9]+)", name)
        evaluation = os.path.join(runs, name, "evaluation.json")
        if not match or not os.path.exists(evaluation):
            continue
        episodes, mean = episode_means(evaluation)
        last = final_row(os.path.join(runs, name))
        policy = "appo" if match.group(1) == "appo" else "fixed-alpha"
        out.writerow([name, policy, match.group(2) or "", match.group(3), episodes, f"{mean['congruence']:.4g}",
                      f"{mean['average_time']:.4g}", f"{mean['conflict_rate']:.4g}", last.get("alpha_mean", ""),
                      last.get("alpha_abs_mean", "")])


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
