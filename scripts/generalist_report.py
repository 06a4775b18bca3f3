#!/usr/bin/env python3
"""A policy's zero-shot results on named tasks beside greedy's, from `ffr eval --beside greedy`
folders laid out as EVAL/s<seed>/<task>-n<N> (docs/results.md, the generalist):

    for s in 1 2 3; do for n in 12 20; do for t in r2t r2a r2phi; do
      build/apps/ffr eval --policy runs/generalist/n20/runs/appo-random-s$s --task $t --modules $n \\
        --episodes 20 --seed 1000 --deterministic --beside greedy --out runs/generalist/eval/s$s/$t-n$n
    done; done; done
    scripts/generalist_report.py runs/generalist/eval --out docs/data/generalist/n20-named.csv
    scripts/generalist_report.py --curve runs/generalist/n20-12m/runs/appo-random-s{1,2,3}

Per task and N: the mean over the seeds of MC, AT and CR with the mean episode SEM and the
SEM over the seeds, greedy's on the same episodes, and whether the generalist targets hold
(MC >= 95 and CR <= greedy's). --curve prints the learning curve of training runs instead:
training MC, CR, AT and mean alpha from their metrics.csv, each the mean of the 10 iterations
up to a budget point, averaged over the runs. --checks counts the generalist issue's 21 checks
in the CSV of `ffr analyze generalize --policy ... --test r2t,r2a,r2phi,random,holdout
--test-modules 12,20,48`, against the specialists' MC in --specialists CSV:N ... (compare
tables of the controller study, their appo rows)."""
import argparse
import csv
import json
import os
import re
import statistics
import sys

from report_common import sem_of, write_csv



CURVE_POINTS = [0.5e6, 1e6, 2e6, 4e6, 6e6, 8e6, 10e6, 12e6]
CURVE_COLUMNS = ("MC", "CR", "AT", "alpha_mean")


def print_curve(runs):
    """The training curve of `runs`, at each budget point that every run reached."""
    tables = [list(csv.DictReader(open(os.path.join(run, "metrics.csv")))) for run in runs]
    print("| agent-steps | training MC | training CR | training AT (s) | mean α |")
    print("|---|---|---|---|---|")
    for point in CURVE_POINTS:
        if any(float(rows[-1]["agent_steps"]) < 0.9 * point for rows in tables):
            break
        means = {key: [] for key in CURVE_COLUMNS}
        for rows in tables:
            last = max(i for i, row in enumerate(rows) if float(row["agent_steps"]) <= point)
            window = rows[max(0, last - 9):last + 1]
            for key in CURVE_COLUMNS:
                means[key].append(statistics.mean(float(row[key]) for row in window))
        mc, cr, at, alpha = (statistics.mean(means[key]) for key in CURVE_COLUMNS)
        print(f"| {point / 1e6:g}M | {mc:.1f} | {cr:.1f} | {at:.2f} | {alpha:.2f} |")


NAMED = ("r2t", "r2a", "r2phi")


def generalist_checks(analysis, specialists):
    """The 21 checks (name, met, detail) of an analyze-generalize CSV: zero-shot MC >= 95 and CR
    <= greedy's on the named tasks at N = 12 and 20 (12), random at N = 48 within 5 MC points of
    greedy (1), the held-out pairs' MC >= 95 and CR <= greedy's (2), and MC within 2 points of
    the specialist on each named task at N = 12 and 20 (6)."""
    rows = {(r["test_task"], r["modules"], r["controller"]): r for r in csv.DictReader(open(analysis))}

    def cell(task, modules, controller="policy"):
        row = rows.get((task, modules, controller))
        if row is None:
            sys.exit(f"generalist_report: {analysis} has no {controller} row for {task} at N = {modules}")
        return float(row["MC"]), float(row["CR"])

    checks = []
    for n in ("12", "20"):
        for task in NAMED:
            (mc, cr), (_, greedy_cr) = cell(task, n), cell(task, n, "greedy")
            checks.append((f"{task} N={n} MC >= 95", mc >= 95, f"{mc:.1f}"))
            checks.append((f"{task} N={n} CR <= greedy", cr <= greedy_cr, f"{cr:.1f} against {greedy_cr:.1f}"))
    (mc, _), (greedy_mc, _) = cell("random", "48"), cell("random", "48", "greedy")
    checks.append(("random N=48 MC within 5 of greedy", mc >= greedy_mc - 5, f"{mc:.1f} against {greedy_mc:.1f}"))
    every = [m for (task, m, c) in rows if task == "holdout" and c == "policy" and "-" in m]
    if not every:
        sys.exit(f"generalist_report: {analysis} has no row of all held-out pairs (test holdout)")
    (mc, cr), (_, greedy_cr) = cell("holdout", every[0]), cell("holdout", every[0], "greedy")
    checks.append(("held out MC >= 95", mc >= 95, f"{mc:.1f}"))
    checks.append(("held out CR <= greedy", cr <= greedy_cr, f"{cr:.1f} against {greedy_cr:.1f}"))
    for spec in specialists:
        path, _, n = spec.rpartition(":")
        if not path or n not in ("12", "20"):
            sys.exit(f"generalist_report: --specialists takes CSV:N with N 12 or 20, got '{spec}'")
        table = {r["task"]: float(r["MC"]) for r in csv.DictReader(open(path)) if r["method"] == "appo"}
        for task in NAMED:
            if task not in table:
                sys.exit(f"generalist_report: {path} has no appo row for {task}")
            mc, _ = cell(task, n)
            checks.append((f"{task} N={n} MC within 2 of the specialist", mc >= table[task] - 2,
                           f"{mc:.1f} against {table[task]:.1f}"))
    return checks


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("eval", nargs="?", help="folder holding s<seed>/<task>-n<N> eval folders")
    parser.add_argument("--curve", nargs="+", metavar="RUN", help="training runs whose learning curve to print")
    parser.add_argument("--out", help="the CSV to write (atomically)")
    parser.add_argument("--checks", metavar="CSV", help="an analyze-generalize CSV whose 21 checks to count")
    parser.add_argument("--specialists", nargs="+", default=[], metavar="CSV:N",
                        help="with --checks: the specialists' compare tables at N = 12 and 20")
    args = parser.parse_args()
    if args.curve:
        print_curve(args.curve)
        return
    if args.checks:
        if len(args.specialists) != 2:
            parser.error("--checks needs --specialists for N = 12 and N = 20")
        checks = generalist_checks(args.checks, args.specialists)
        print("| check | met | value |")
        print("|---|---|---|")
        for name, met, detail in checks:
            print(f"| {name} | {'met' if met else '**not met**'} | {detail} |")
        print(f"{sum(met for _, met, _ in checks)} of {len(checks)} checks met")
        return
    if not args.eval:
        parser.error("give an eval folder, or --curve RUN ...")
    cells = {}
    for seed_dir in sorted(os.listdir(args.eval)):
        if not re.fullmatch(r"s\d+", seed_dir):
            continue
        for case in sorted(os.listdir(os.path.join(args.eval, seed_dir))):
            match = re.fullmatch(r"(.+)-n(\d+)", case)
            settings_path = os.path.join(args.eval, seed_dir, case, "settings.json")
            if not match or not os.path.exists(settings_path):
                continue
            run = json.load(open(settings_path))
            if "beside" not in run:
                sys.exit(f"generalist_report: {settings_path} has no greedy beside it (ffr eval --beside greedy)")
            mine = json.load(open(os.path.join(args.eval, seed_dir, case, "summary.json")))
            cells.setdefault((match[1], int(match[2])), []).append((mine, run["beside"]["summary"]))
    if not cells:
        sys.exit(f"generalist_report: no s<seed>/<task>-n<N> folders in {args.eval}")
    rows = []
    for (task, n), runs in sorted(cells.items(), key=lambda c: (c[0][1], c[0][0])):
        row = {"task": task, "modules": n, "seeds": len(runs)}
        for key in ("MC", "AT", "CR"):
            values = [mine[key]["mean"] for mine, _ in runs]
            row[key] = statistics.mean(values)
            row[key + "_sem"] = statistics.mean(mine[key]["sem"] for mine, _ in runs)
            row[key + "_seed_sem"] = sem_of(values)
            row["greedy_" + key] = statistics.mean(greedy[key]["mean"] for _, greedy in runs)
        row["MC_met"] = row["MC"] >= 95
        row["CR_met"] = row["CR"] <= row["greedy_CR"]
        rows.append(row)
    if args.out:
        write_csv(rows, args.out)
    print("| N | task | MC | AT (s) | CR | greedy MC / AT / CR | MC ≥ 95 | CR ≤ greedy |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['modules']} | {r['task']} | {r['MC']:.1f} ± {r['MC_sem']:.1f} [{r['MC_seed_sem']:.1f}] | "
              f"{r['AT']:.2f} | {r['CR']:.1f} ± {r['CR_sem']:.1f} [{r['CR_seed_sem']:.1f}] | "
              f"{r['greedy_MC']:.1f} / {r['greedy_AT']:.2f} / {r['greedy_CR']:.1f} | "
              f"{'met' if r['MC_met'] else '**not met**'} | {'met' if r['CR_met'] else '**not met**'} |")


if __name__ == "__main__":
    main()
