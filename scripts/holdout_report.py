#!/usr/bin/env python3
"""A controller's results on the held-out benchmark (data/tasks/holdout), from one
folder per seed, each holding one result folder per pair (scripts/holdout_eval.sh):

    scripts/holdout_eval.sh greedy runs/holdout-greedy
    scripts/holdout_report.py runs/holdout-greedy --out docs/data/generalist/holdout-greedy.csv
    scripts/holdout_report.py runs/generalist/holdout/s{1,2,3} --beside runs/holdout-greedy

Writes a CSV row per pair (MC, AT and CR averaged over the folders; the episode SEM of one
folder, or the SEM over the folders when there are several) and prints the means over the
pairs, over all of them and by range of N, with the SEM over the pairs and, for several
folders, over the seeds in brackets. --beside adds another controller's means (greedy's)."""
import argparse
import json
import os
import statistics
import sys

from report_common import sem_of, write_csv

RANGES = [(8, 32), (8, 16), (17, 24), (25, 32)]



def load(folder, pairs):
    """Per pair, the summary of `folder`'s result for it."""
    summaries = []
    for k in range(len(pairs)):
        path = os.path.join(folder, f"{k:02d}", "summary.json")
        if not os.path.exists(path):
            sys.exit(f"holdout_report: {path} is missing: every pair needs its results")
        summaries.append(json.load(open(path)))
    return summaries


def range_means(pairs, per_folder, lo, hi, key):
    """The mean over the pairs with N in [lo, hi] of each folder's `key`."""
    chosen = [k for k, p in enumerate(pairs) if lo <= p["modules"] <= hi]
    return [statistics.mean(f[k][key]["mean"] for k in chosen) for f in per_folder], chosen


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", help="folders (one per seed) holding one result folder per pair")
    parser.add_argument("--manifest", default="data/tasks/holdout/holdout.json", help="the benchmark's manifest")
    parser.add_argument("--beside", help="another controller's folder (greedy) to print beside")
    parser.add_argument("--out", help="the CSV to write (atomically)")
    args = parser.parse_args()
    pairs = json.load(open(args.manifest))["pairs"]
    per_folder = [load(folder, pairs) for folder in args.runs]
    beside = load(args.beside, pairs) if args.beside else None
    rows = []
    for k, pair in enumerate(pairs):
        row = {"pair": pair["name"], "modules": pair["modules"], "target_holes": pair["target"]["holes"]}
        for key in ("MC", "AT", "CR"):
            values = [f[k][key]["mean"] for f in per_folder]
            row[key] = statistics.mean(values)
            row[key + "_sem"] = per_folder[0][k][key]["sem"] if len(values) == 1 else sem_of(values)
        row["episodes"] = sum(f[k]["episodes"] for f in per_folder)
        row["seeds"] = len(per_folder)
        rows.append(row)
    if args.out:
        write_csv(rows, args.out)
    print("| pairs | N | MC | AT (s) | CR | pairs with MC < 95 |" + (" beside: MC / AT / CR |" if beside else ""))
    print("|---|---|---|---|---|---|" + ("---|" if beside else ""))
    for lo, hi in RANGES:
        cells = []
        for key, digits in (("MC", 1), ("AT", 2), ("CR", 1)):
            seeds, chosen = range_means(pairs, per_folder, lo, hi, key)
            pooled = [rows[k][key] for k in chosen]
            text = f"{statistics.mean(pooled):.{digits}f}"
            if key != "AT":
                text += f" ± {sem_of(pooled):.{digits}f}" + (f" [{sem_of(seeds):.{digits}f}]" if len(seeds) > 1 else "")
            cells.append(text)
        low = sum(rows[k]["MC"] < 95 for k in chosen)
        line = f"| {len(chosen)} | {lo}–{hi} | {' | '.join(cells)} | {low} |"
        if beside:
            other = [range_means(pairs, [beside], lo, hi, key)[0][0] for key in ("MC", "AT", "CR")]
            line += f" {other[0]:.1f} / {other[1]:.2f} / {other[2]:.1f} |"
        print(line)


if __name__ == "__main__":
    main()
