#!/usr/bin/env python3
"""The controller study's targets (docs/results.md) on `ffr compare` tables: each method's
MC, AT and CR against greedy's on the same episodes, and which targets it meets.

    scripts/controller_report.py docs/data/controller/n12-res-cc3.csv --modules 12
    scripts/controller_report.py docs/data/controller/n12-tune-res-cc*.csv --modules 12 --score appo
    scripts/controller_report.py docs/data/controller/n20-res-{cb1,A5}.csv --diff appo

Targets at N <= 20: MC >= greedy - 1, CR <= greedy / 2 + 1, AT <= 1.1 greedy. At N >= 32:
MC >= greedy, CR <= greedy / 2, AT <= greedy. --score prints, per table, how many of the
targets a method meets over all its tasks and its mean CR (the tuning rule's score). --diff
prints, for two tables, the second's MC, AT and CR minus the first's per task, in units of
the combined episode SEM and [seed SEM]."""
import argparse
import csv
import os
import statistics
import sys

from report_common import separation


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


DECIMALS = {"MC": 1, "AT": 2, "CR": 1}


def verdict(row, greedy, modules):
    """"met" or "**not met**" for each target; where the figure and its bound print alike at
    the table's precision, the exact pair follows, so a miss by 0.03 does not read as a tie."""
    met = checks(row, greedy, modules)
    bounds = dict(zip(("MC", "CR", "AT"), targets(greedy, modules)))
    marks = []
    for metric in ("MC", "CR", "AT"):
        mark = "met" if met[metric] else "**not met**"
        value, bound, places = float(row[metric]), bounds[metric], DECIMALS[metric]
        if f"{value:.{places}f}" == f"{bound:.{places}f}" and value != bound:
            mark += f" ({value:.{places + 2}f} against {bound:.{places + 2}f})"
        marks.append(mark)
    return " | ".join(marks)


def figure(row, metric):
    """mean ± episode SEM, and [seed SEM] where the table has one."""
    places = DECIMALS[metric]
    text = f"{float(row[metric]):.{places}f} ± {float(row[metric + '_sem']):.{places}f}"
    seed = row.get(metric + "_seed_sem")
    return text + (f" [{float(seed):.{places}f}]" if seed else "")


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    greedy = {r["task"]: r for r in rows if r["method"] == "greedy"}
    missing = sorted({r["task"] for r in rows} - set(greedy))
    if missing:
        sys.exit(f"controller_report: {path} has no greedy row for {', '.join(missing)}")
    return rows, greedy


def method_rows(path, method):
    """{task: row} of `method` in the table at `path`; exits naming the table if it has none."""
    rows, _ = read(path)
    mine = {r["task"]: r for r in rows if r["method"] == method}
    if not mine:
        sys.exit(f"controller_report: {path} has no row for {method}")
    return mine


def print_differences(first, second, method):
    """The second table's figures of `method` minus the first's, task by task."""
    a, b = method_rows(first, method), method_rows(second, method)
    print("| task | MC | AT (s) | CR |")
    print("|---|---|---|---|")
    for task in [t for t in a if t in b]:
        cells = []
        for metric in ("MC", "AT", "CR"):
            episode, difference = separation(a[task], b[task], metric, metric + "_sem")
            seed, _ = separation(a[task], b[task], metric, metric + "_seed_sem")
            cell = f"{difference:+.2f}" if metric == "AT" else f"{difference:+.1f}"
            cell += f" ({episode:+.1f})" if episode is not None else ""
            cells.append(cell + (f" [{seed:+.1f}]" if seed is not None else ""))
        print(f"| {task} | " + " | ".join(cells) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tables", nargs="+", help="ffr compare table.csv files")
    parser.add_argument("--modules", type=int, help="the tables' module count (sets the targets; not for --diff)")
    parser.add_argument("--score", metavar="METHOD", help="print the tuning score of METHOD per table")
    parser.add_argument("--diff", metavar="METHOD",
                        help="print the second table's figures of METHOD minus the first's, in SEMs")
    args = parser.parse_args()
    if args.diff:
        if len(args.tables) != 2:
            parser.error(f"--diff compares two tables, got {len(args.tables)}")
        print_differences(*args.tables, args.diff)
        return
    if args.modules is None:
        parser.error("--modules is required: it sets the targets")
    if args.score:
        print("| table | targets met | mean CR |")
        print("|---|---|---|")
        for path in args.tables:
            rows, greedy = read(path)
            mine = list(method_rows(path, args.score).values())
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
            marks = verdict(r, g, args.modules)
            print(f"| {name} | {r['task']} | {r['method']} | {figure(r, 'MC')} | {figure(r, 'AT')} | {figure(r, 'CR')} | "
                  f"{float(g['MC']):.1f} / {float(g['AT']):.2f} / {float(g['CR']):.1f} | {marks} |")


if __name__ == "__main__":
    main()
