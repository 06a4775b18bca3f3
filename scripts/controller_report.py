#!/usr/bin/env python3
"""The controller study's targets (docs/results.md) on `ffr compare` tables: each method's
MC, AT and CR against greedy's on the same episodes, and which targets it meets.

    scripts/controller_report.py docs/data/controller/n12-res-cc3.csv --modules 12
    scripts/controller_report.py docs/data/controller/n12-tune-res-cc*.csv --modules 12 --score appo

Targets at N <= 20: MC >= greedy - 1, CR <= greedy / 2 + 1, AT <= 1.1 greedy. At N >= 32:
MC >= greedy, CR <= greedy / 2, AT <= greedy. --score prints, per table, how many of the
targets a method meets over all its tasks and its mean CR (the tuning rule's score)."""
import argparse
import csv
import os
import statistics
import sys


def targets(greedy, modules):
    """(MC floor, CR ceiling, AT ceiling) from greedy's row at `modules` modules."""
    mc, cr, at = float(greedy["MC"]), float(greedy["CR"]), float(greedy["AT"])
    if modules <= 20:
        return mc - 1, cr / 2 + 1, 1.1 * at
    return mc, cr / 2, at


def checks(row, greedy, modules):
    """Whether `row` meets each target: {"MC": bool, "CR": bool, "AT": bool}."""
    mc_floor, cr_ceiling, at_ceiling = targets(greedy, modules)
    return {"MC": float(row["MC"]) >= mc_floor, "CR": float(row["CR"]) <= cr_ceiling,
            "AT": float(row["AT"]) <= at_ceiling}


def figure(row, metric):
    """mean ± episode SEM, and [seed SEM] where the table has one."""
    text = f"{float(row[metric]):.1f} ± {float(row[metric + '_sem']):.1f}" if metric != "AT" else \
        f"{float(row[metric]):.2f} ± {float(row[metric + '_sem']):.2f}"
    seed = row.get(metric + "_seed_sem")
    return text + (f" [{float(seed):.1f}]" if seed else "")


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    greedy = {r["task"]: r for r in rows if r["method"] == "greedy"}
    missing = sorted({r["task"] for r in rows} - set(greedy))
    if missing:
        sys.exit(f"controller_report: {path} has no greedy row for {', '.join(missing)}")
    return rows, greedy


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tables", nargs="+", help="ffr compare table.csv files")
    parser.add_argument("--modules", type=int, required=True, help="the tables' module count (sets the targets)")
    parser.add_argument("--score", metavar="METHOD", help="print the tuning score of METHOD per table")
    args = parser.parse_args()
    if args.score:
        print("| table | targets met | mean CR |")
        print("|---|---|---|")
        for path in args.tables:
            rows, greedy = read(path)
            mine = [r for r in rows if r["method"] == args.score]
            if not mine:
                sys.exit(f"controller_report: {path} has no row for {args.score}")
            met = sum(sum(checks(r, greedy[r["task"]], args.modules).values()) for r in mine)
            mean_cr = statistics.fmean(float(r["CR"]) for r in mine)
            print(f"| {os.path.splitext(os.path.basename(path))[0]} | {met} of {3 * len(mine)} | {mean_cr:.2f} |")
        return
    print("| table | task | method | MC | AT (s) | CR | greedy MC / AT / CR | MC | CR | AT |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for path in args.tables:
        rows, greedy = read(path)
        name = os.path.splitext(os.path.basename(path))[0]
        for r in rows:
            if r["method"] == "greedy":
                continue
            g = greedy[r["task"]]
            met = checks(r, g, args.modules)
            marks = " | ".join("met" if met[m] else "**not met**" for m in ("MC", "CR", "AT"))
            print(f"| {name} | {r['task']} | {r['method']} | {figure(r, 'MC')} | {figure(r, 'AT')} | {figure(r, 'CR')} | "
                  f"{float(g['MC']):.1f} / {float(g['AT']):.2f} / {float(g['CR']):.1f} | {marks} |")


if __name__ == "__main__":
    main()
