#!/usr/bin/env python3
"""The Schelling diagram's table (docs/results-history.md): per k, the focal module's return when it
cooperates and when it defects, and its gain from defecting with its seed SEM (in seed SEMs).
Given a second diagram, also the difference of the two gains with their seed SEMs combined
(the two diagrams' policies are not paired with each other).

    scripts/schelling_report.py WITH.csv [WITHOUT.csv]

Reads the schelling.csv that `ffr analyze schelling --seeds ...` writes (more than one seed).
"""
import csv
import math
import sys

from report_common import in_sems


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or not rows[0].get("defect_gain_seed_sem"):
        sys.exit(f"schelling_report: '{path}' has no seed SEMs (a diagram of one seed, or not a schelling.csv)")
    return rows


def cells(row):
    gain, sem = float(row["defect_gain_mean"]), float(row["defect_gain_seed_sem"])
    return (f"{float(row['cooperate_mean']):+.2f} / {float(row['defect_mean']):+.2f}",
            f"{gain:+.2f} ± {sem:.2f} ({in_sems(gain, sem):+.1f})", gain, sem)


def main(paths):
    if not 1 <= len(paths) <= 2:
        sys.exit(__doc__.split("\n\n")[1])
    diagrams = [read(p) for p in paths]
    if len(diagrams) == 2 and [r["k"] for r in diagrams[0]] != [r["k"] for r in diagrams[1]]:
        sys.exit("schelling_report: the two diagrams have different k")
    header = "| k | C / D | gain |" + (" C / D | gain | difference |" if len(diagrams) == 2 else "")
    lines = [header, "|" + "---|" * (header.count("|") - 1)]
    for rows in zip(*diagrams):
        shown = [cells(r) for r in rows]
        line = f"| {rows[0]['k']} | " + " | ".join(f"{c[0]} | {c[1]}" for c in shown) + " |"
        if len(shown) == 2:
            difference, sem = shown[0][2] - shown[1][2], math.hypot(shown[0][3], shown[1][3])
            line += f" {difference:+.2f} ± {sem:.2f} ({in_sems(difference, sem):+.1f}) |"
        lines.append(line)
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1:])
