#!/usr/bin/env python3
"""One controller's results on the held-out benchmark (data/tasks/holdout), from one
`ffr rollout` or `ffr eval` folder per pair, named by the pair's index:

    for k in $(seq -w 0 49); do
      build/apps/ffr rollout --task data/tasks/holdout/$k-start.json:data/tasks/holdout/$k-target.json \\
        --controller greedy --episodes 20 --seed 1000 --out runs/holdout-greedy/$k
    done
    scripts/holdout_report.py runs/holdout-greedy --out docs/data/generalist/holdout-greedy.csv

Writes a CSV row per pair (MC, AT, CR with their episode SEMs) and prints the means over
the pairs, over all of them and by range of N."""
import argparse
import csv
import json
import os
import statistics
import sys

RANGES = [(8, 16), (17, 24), (25, 32)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", help="folder holding one result folder per pair: 00, 01, ...")
    parser.add_argument("--manifest", default="data/tasks/holdout/holdout.json", help="the benchmark's manifest")
    parser.add_argument("--out", help="the CSV to write (atomically)")
    args = parser.parse_args()
    pairs = json.load(open(args.manifest))["pairs"]
    rows = []
    for k, pair in enumerate(pairs):
        path = os.path.join(args.runs, f"{k:02d}", "summary.json")
        if not os.path.exists(path):
            sys.exit(f"holdout_report: {path} is missing: every pair needs its results")
        s = json.load(open(path))
        rows.append({"pair": pair["name"], "modules": pair["modules"], "target_holes": pair["target"]["holes"],
                     "MC": s["MC"]["mean"], "MC_sem": s["MC"]["sem"], "AT": s["AT"]["mean"], "AT_sem": s["AT"]["sem"],
                     "CR": s["CR"]["mean"], "CR_sem": s["CR"]["sem"], "episodes": s["episodes"]})
    if args.out:
        os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
        with open(args.out + ".tmp", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        os.replace(args.out + ".tmp", args.out)
    print("| pairs | N | MC | AT (s) | CR | pairs with MC < 95 |")
    print("|---|---|---|---|---|---|")
    for lo, hi in [(8, 32)] + RANGES:
        chosen = [r for r in rows if lo <= r["modules"] <= hi]
        mean = lambda key: statistics.mean(r[key] for r in chosen)
        sem = lambda key: statistics.stdev(r[key] for r in chosen) / len(chosen) ** 0.5
        print(f"| {len(chosen)} | {lo}–{hi} | {mean('MC'):.1f} ± {sem('MC'):.1f} | {mean('AT'):.2f} | "
              f"{mean('CR'):.1f} ± {sem('CR'):.1f} | {sum(r['MC'] < 95 for r in chosen)} |")


if __name__ == "__main__":
    main()
