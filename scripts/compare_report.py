#!/usr/bin/env python3
"""Two methods of an `ffr compare` table against each other, task by task (docs/results-history.md).

For MC and CR it prints the difference (second method minus first) and that difference in
units of the combined SEM, sqrt(SEM_1^2 + SEM_2^2), once with the episode SEM (MC_sem,
CR_sem) and once with the seed SEM (MC_seed_sem, CR_seed_sem; "-" where the table has none).

    scripts/compare_report.py TABLE.csv [FIRST SECOND]     (default: ippo1 appo)

With --per-seed it prints, for every task and method of a compare output folder, each
seed's MC, AT and CR means over its test episodes, read from the folder's
evaluations/<method>-<task>-s<seed>-compare.json (the runs behind a table's pooled row).

    scripts/compare_report.py --per-seed COMPARE_DIR
"""
import csv
import os
import re
import sys

from report_common import episode_means, separation


def per_seed(folder):
    evaluations = os.path.join(folder, "evaluations")
    if not os.path.isdir(evaluations):
        sys.exit(f"error: '{folder}' has no evaluations/ folder (is it an `ffr compare --out` folder?)")
    cells = {}
    for name in os.listdir(evaluations):
        match = re.fullmatch(r"([^-]+)-(.+)-s([0-9]+)-compare\.json", name)
        if not match:
            continue
        _, means = episode_means(os.path.join(evaluations, name))
        cells.setdefault((match.group(2), match.group(1)), []).append(
            (int(match.group(3)), means["congruence"], means["average_time"], means["conflict_rate"]))
    if not cells:
        sys.exit(f"error: no <method>-<task>-s<seed>-compare.json in '{evaluations}'")
    lines = ["| task | method | seeds | per-seed MC | per-seed AT | per-seed CR |", "|---|---|---|---|---|---|"]
    for (task, method), seeds in sorted(cells.items()):
        seeds.sort()
        columns = [" ".join(f"{s[k]:.{places}f}" for s in seeds) for k, places in ((1, 1), (2, 2), (3, 1))]
        lines.append(f"| {task} | {method} | {','.join(str(s[0]) for s in seeds)} | " + " | ".join(columns) + " |")
    print("\n".join(lines))


def main(argv):
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return
    if len(argv) == 3 and argv[1] == "--per-seed":
        return per_seed(argv[2])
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
            episode, difference = separation(a, b, metric, metric + "_sem")
            seed, _ = separation(a, b, metric, metric + "_seed_sem")
            lines.append(f"| {task} | {metric} | {float(a[metric]):.1f} | {float(b[metric]):.1f} | "
                         f"{difference:+.1f} | {episode:+.2f} | " + ("-" if seed is None else f"{seed:+.2f}") + " |")
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv)
