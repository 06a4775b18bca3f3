#!/usr/bin/env python3
"""Two methods of an `ffr compare` table against each other, task by task (docs/results.md).

For MC and CR it prints the difference (second method minus first) and that difference in
units of the combined SEM, sqrt(SEM_1^2 + SEM_2^2), once with the episode SEM (MC_sem,
CR_sem) and once with the seed SEM (MC_seed_sem, CR_seed_sem; "-" where the table has none).

    scripts/compare_report.py TABLE.csv [FIRST SECOND]     (default: ippo1 appo)
"""
import csv
import math
import sys


def separation(a, b, metric, sem_column):
    """(b - a) over the combined SEM of `sem_column`, or None where either SEM is missing."""
    sa, sb = a.get(sem_column), b.get(sem_column)
    if not sa or not sb:
        return None
    sem = math.hypot(float(sa), float(sb))
    difference = float(b[metric]) - float(a[metric])
    return difference / sem if sem > 0 else math.copysign(math.inf, difference)


def main(argv):
    if len(argv) not in (2, 4):
        sys.exit(__doc__.strip())
    first, second = (argv[2], argv[3]) if len(argv) == 4 else ("ippo1", "appo")
    with open(argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    by_key = {(r["task"], r["method"]): r for r in rows}
    tasks = list(dict.fromkeys(r["task"] for r in rows))
    lines = [f"| task | metric | {first} | {second} | difference | episode SEMs | seed SEMs |", "|---|---|---|---|---|---|---|"]
    for task in tasks:
        a, b = by_key.get((task, first)), by_key.get((task, second))
        if a is None or b is None:
            sys.exit(f"error: {argv[1]} has no row for {first} or {second} on {task}")
        for metric in ("MC", "CR"):
            episode = separation(a, b, metric, metric + "_sem")
            seed = separation(a, b, metric, metric + "_seed_sem")
            lines.append(f"| {task} | {metric} | {float(a[metric]):.1f} | {float(b[metric]):.1f} | "
                         f"{float(b[metric]) - float(a[metric]):+.1f} | {episode:+.2f} | "
                         + ("-" if seed is None else f"{seed:+.2f}") + " |")
    print("\n".join(lines))

if __name__ == "__main__":
    main(sys.argv)
