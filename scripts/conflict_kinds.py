#!/usr/bin/env python3
"""Count the conflicts of recorded episodes by kind and by when they happened.

Reads the episode records (episodes/*.json) that `ffr rollout --out DIR` or `ffr eval --render
--out DIR` wrote, and prints one row per folder: the events of each kind (SPEC §5), and how
many disintegrations fell in the first --early control steps, where a latch that gives way
under the modules' first pull from rest shows. Two columns count modules, as CR does (SPEC §5:
a module once, however many conflicts it causes): the causes per episode, and those of them
whose first conflict fell in the first --early steps. --csv writes the same rows to a file.
--latches also lists, per folder, which latches (cause, other module) gave way in those
steps, with the number of episodes in which each did: a latch that breaks in every episode
is one the start shape and the controller break together.

    scripts/conflict_kinds.py runs/greedy-r2a-n20 runs/appo-r2a-n20 --early 2
"""
import argparse
import collections
import glob
import json
import os
import sys

from report_common import write_csv

KINDS = ("collision", "disintegration", "closure")


def count(folder, early):
    """The episodes of `folder`, its events by kind, and its disintegrations at steps <= early."""
    paths = sorted(glob.glob(os.path.join(folder, "episodes", "*.json")))
    if not paths:
        raise SystemExit(f"error: {folder} holds no episode records (episodes/*.json); "
                         "write them with ffr rollout --out or ffr eval --render --out")
    kinds = collections.Counter()
    early_breaks = 0
    early_latches = collections.Counter()
    causes = early_causes = 0
    for path in paths:
        try:
            with open(path) as f:
                events = json.load(f)["events"]
        except (OSError, ValueError, KeyError) as e:
            raise SystemExit(f"error: {path} is not an episode record: {e}")
        broken = set()
        first_step = {}
        for event in events:
            first_step[event["cause"]] = min(first_step.get(event["cause"], event["step"]), event["step"])
            kinds[event["kind"]] += 1
            if event["kind"] == "disintegration" and event["step"] <= early:
                early_breaks += 1
                broken.add((event["cause"], event.get("other")))
        early_latches.update(broken)
        causes += len(first_step)
        early_causes += sum(step <= early for step in first_step.values())
    row = {"folder": folder, "episodes": len(paths), **{k: kinds[k] for k in KINDS},
           "causes_per_episode": round(causes / len(paths), 2),
           f"causes_first_at_step_le_{early}": round(early_causes / len(paths), 2),
           f"disintegration_step_le_{early}": early_breaks}
    return row, early_latches


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", help="folders holding episodes/*.json")
    parser.add_argument("--early", type=int, default=2, help="control steps that count as the start (default 2)")
    parser.add_argument("--csv", help="also write the rows to this CSV file")
    parser.add_argument("--latches", action="store_true",
                        help="also list the latches that gave way in the first --early steps")
    args = parser.parse_args(argv)
    if args.early < 1:
        parser.error("--early must be >= 1")
    counted = [count(folder, args.early) for folder in args.folders]
    rows = [row for row, _ in counted]
    columns = list(rows[0])
    print(" | ".join(columns))
    for row in rows:
        print(" | ".join(str(row[c]) for c in columns))
    if args.latches:
        for row, latches in counted:
            print(f"\n{row['folder']}: latches broken in steps <= {args.early} (cause -> other: episodes of {row['episodes']})")
            # A record without the other module (None) sorts first among its cause's latches.
            order = sorted(latches.items(), key=lambda item: (-item[1], item[0][0], -1 if item[0][1] is None else item[0][1]))
            for (cause, other), episodes in order:
                print(f"{cause} -> {other}: {episodes}")
    if args.csv:
        write_csv(rows, args.csv)
    return 0


if __name__ == "__main__":
    sys.exit(main())
