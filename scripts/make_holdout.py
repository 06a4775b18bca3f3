#!/usr/bin/env python3
"""Writes data/tasks/holdout/: the generalist's held-out benchmark (docs/shapes.md), 50 pairs
of random shapes with N from 8 to 32, each N twice, every third target with one hole.

    scripts/make_holdout.py [--ffr build/apps/ffr] [--out data/tasks/holdout]

The shapes come from `ffr shapes generate random` with seeds from 2^63 up, the range kept for
held-out shapes (kHoldoutShapeSeeds, src/env/shapes.hpp), which a training draw must stay
below: pair k's start has seed 2^63 + 2k, its target 2^63 + 2k + 1. tests/test_data.cpp
regenerates every file from holdout.json and compares."""
import argparse
import json
import os
import subprocess
import sys

RESERVED = 1 << 63
PAIRS = 50


def pair_spec(k):
    modules = 8 + k // 2  # 8, 8, 9, 9, ..., 32, 32
    return {"name": f"holdout-{k:02d}", "modules": modules,
            "start": {"file": f"{k:02d}-start.json", "seed": RESERVED + 2 * k, "holes": 0},
            "target": {"file": f"{k:02d}-target.json", "seed": RESERVED + 2 * k + 1, "holes": 1 if k % 3 == 2 else 0}}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ffr", default="build/apps/ffr", help="the ffr binary")
    parser.add_argument("--out", default="data/tasks/holdout", help="the folder to write")
    args = parser.parse_args()
    if not os.access(args.ffr, os.X_OK):
        sys.exit(f"make_holdout: {args.ffr} is not built (run scripts/build.sh)")
    os.makedirs(args.out, exist_ok=True)
    pairs = [pair_spec(k) for k in range(PAIRS)]
    for pair in pairs:
        for role in ("start", "target"):
            shape = pair[role]
            subprocess.run([args.ffr, "shapes", "generate", "random", "--modules", str(pair["modules"]),
                            "--seed", str(shape["seed"]), "--holes", str(shape["holes"]),
                            "--out", os.path.join(args.out, shape["file"])], check=True, stdout=subprocess.DEVNULL)
    manifest = {"description": "The generalist's held-out benchmark: random start and target shapes from "
                               "seeds that training never draws (docs/shapes.md). Made by scripts/make_holdout.py.",
                "pairs": pairs}
    path = os.path.join(args.out, "holdout.json")
    with open(path + ".tmp", "w") as f:
        json.dump(manifest, f, indent=2)
        f.write("\n")
    os.replace(path + ".tmp", path)
    print(f"wrote {path} and {2 * PAIRS} shape files")


if __name__ == "__main__":
    main()
