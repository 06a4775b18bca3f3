#!/usr/bin/env python3
"""Markdown tables and the decision criteria of the dilemma study (docs/results-history.md).

Reads the sweep CSVs that scripts/study.sh copies to docs/data/study/ and prints, per cell
(preset, task, N), the grid with its references and the two criteria fixed before the grid
ran: the issue's (two alphas differ by more than 2 SEM in MC or CR) and the dilemma's (the
better of alpha = 0.5 and 1 beats alpha = 0 by more than 2 SEM in MC, or in CR). The
dilemma criterion is given in episode SEMs, as fixed before the grid, and in seed SEMs (the
SEM of the per-seed means): a sweep CSV's MC_seed_sem and CR_seed_sem columns, or, for
sweeps written before those columns, the seeds' rows of the cell's <cell>-runs.csv beside it.
With that runs CSV it also counts the seeds on which alpha's run beats alpha = 0's run of
the same seed (same initial networks and episode draws).

    scripts/study_report.py [CSV ...]            (default: docs/data/study/*.csv)
    scripts/study_report.py --summary [CSV ...]  one table, MC / CR of every cell side by side
    scripts/study_report.py --interaction WITH.csv WITHOUT.csv

--interaction asks whether the consequences of one preset (WITH, e.g. bounce) make altruism
pay more than another preset (WITHOUT, e.g. paper) on the same task and N: for each alpha > 0
in both cells, the gain of alpha over alpha = 0 paired by seed in each cell, and the
difference of those gains with the SEM of the two cells' paired gains combined (the presets'
runs are not paired with each other). It needs both cells' runs CSVs.
"""
import csv
import glob
import itertools
import math
import os
import statistics
import sys

from report_common import in_sems, sem_of, separation


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def seed_runs(path):
    """The fixed-alpha training runs of the cell's <cell>-runs.csv, by alpha and seed ({} if
    there is none)."""
    runs_path = path.removesuffix(".csv") + "-runs.csv"
    runs = {}
    if os.path.exists(runs_path):
        for run in read(runs_path):
            if run["policy"] == "fixed-alpha":
                runs.setdefault(float(run["alpha"]), {})[int(run["seed"])] = run
    return runs


def with_seed_sems(grid, runs):
    """The grid's rows with MC_seed_sem and CR_seed_sem filled from the runs where the sweep
    CSV has none (sample standard deviation of the per-seed means over sqrt(seeds))."""
    filled = []
    for r in grid:
        r = dict(r)
        seeds = list(runs.get(float(r["alpha"]), {}).values())
        if not r.get("MC_seed_sem") and len(seeds) > 1:
            for metric in ("MC", "CR"):
                r[metric + "_seed_sem"] = str(sem_of([float(s[metric]) for s in seeds]))
        filled.append(r)
    return filled


def paired_gains(runs, alpha, metric):
    """alpha's metric minus alpha = 0's on each seed that has both runs."""
    selfish, other = runs.get(0.0, {}), runs.get(alpha, {})
    return [float(other[s][metric]) - float(selfish[s][metric]) for s in sorted(set(selfish) & set(other))]


def paired_counts(runs, alpha):
    """On how many seeds alpha's run has a higher MC, and a lower CR, than alpha = 0's run
    of the same seed; None without both alphas' runs."""
    mc, cr = paired_gains(runs, alpha, "MC"), paired_gains(runs, alpha, "CR")
    if not mc:
        return None
    return sum(g > 0 for g in mc), sum(g < 0 for g in cr), len(mc)


def shown_sems(z):
    return "–" if z is None else f"{z:+.1f}"


def cell_report(path):
    rows = read(path)
    runs = seed_runs(path)
    grid = with_seed_sems([r for r in rows if r["policy"] == "fixed-alpha"], runs)
    by_alpha = {float(r["alpha"]): r for r in grid}
    name = path.rsplit("/", 1)[-1].removesuffix(".csv")
    out = [f"#### {name}", "", "| policy | α | seeds × episodes | MC | AT (s) | CR |", "|---|---|---|---|---|---|"]
    for r in rows:
        alpha = f"{float(r['alpha']):.2f}" if r["alpha"] else "–"
        label = r["policy"]
        draws = f"{r['seeds']} × {int(r['episodes']) // int(r['seeds'])}"
        out.append(f"| {label} | {alpha} | {draws} | {float(r['MC']):.1f} ± {float(r['MC_sem']):.1f} | "
                   f"{float(r['AT']):.2f} ± {float(r['AT_sem']):.2f} | {float(r['CR']):.1f} ± {float(r['CR_sem']):.1f} |")
    depends = []
    for a, b in itertools.combinations(grid, 2):
        for metric in ("MC", "CR"):
            z, d = separation(a, b, metric, metric + "_sem")
            if abs(z) > 2:
                depends.append((abs(z), f"{metric} α={a['alpha']}→{b['alpha']}: {d:+.1f} ({z:+.1f} SEM)"))
    depends.sort(reverse=True)
    out += ["", "- issue's criterion (two α differ by > 2 SEM): " +
            ("**met**; largest: " + "; ".join(text for _, text in depends[:3]) if depends else "not met")]
    if 0.0 in by_alpha:
        selfish = by_alpha[0.0]
        gains = []
        for alpha in (0.5, 1.0):
            if alpha not in by_alpha:
                continue
            z_mc, d_mc = separation(selfish, by_alpha[alpha], "MC", "MC_sem")
            z_cr, d_cr = separation(selfish, by_alpha[alpha], "CR", "CR_sem")
            seed_mc, _ = separation(selfish, by_alpha[alpha], "MC", "MC_seed_sem")
            seed_cr, _ = separation(selfish, by_alpha[alpha], "CR", "CR_seed_sem")
            gains.append(f"α={alpha:g}: MC {d_mc:+.1f} ({z_mc:+.1f} SEM; {shown_sems(seed_mc)} seed SEM), "
                         f"CR {d_cr:+.1f} ({z_cr:+.1f} SEM; {shown_sems(seed_cr)} seed SEM)")
            counts = paired_counts(runs, alpha)
            if counts:
                gains[-1] += f", paired by seed: MC higher on {counts[0]}/{counts[2]}, CR lower on {counts[1]}/{counts[2]}"
            verdicts = [text for ok, text in ((z_mc > 2, "MC gains"), (z_cr < -2, "CR falls")) if ok]
            costs = [text for ok, text in ((z_mc < -2, "MC falls"), (z_cr > 2, "CR rises")) if ok]
            if verdicts:
                gains[-1] += " — **altruism pays** (" + ", ".join(verdicts) + ")"
            if costs:
                gains[-1] += " — at a cost (" + ", ".join(costs) + ")"
        out.append("- dilemma criterion (α > 0 against α = 0): " + "; ".join(gains))
    return "\n".join(out) + "\n"


def summary(paths):
    """Rows: the grid's alphas and the references; columns: the cells; entries MC / CR."""
    cells = [(path.rsplit("/", 1)[-1].removesuffix(".csv"), read(path)) for path in paths]
    labels = []
    for _, rows in cells:
        for r in rows:
            label = f"α = {r['alpha']}" if r["policy"] == "fixed-alpha" else r["policy"]
            if label not in labels:
                labels.append(label)
    out = ["| policy | " + " | ".join(name for name, _ in cells) + " |", "|---|" + "---|" * len(cells)]
    for label in labels:
        entries = []
        for _, rows in cells:
            row = next((r for r in rows
                        if (f"α = {r['alpha']}" if r["policy"] == "fixed-alpha" else r["policy"]) == label), None)
            entries.append("–" if row is None else
                           f"{float(row['MC']):.1f} ± {float(row['MC_sem']):.1f} / "
                           f"{float(row['CR']):.1f} ± {float(row['CR_sem']):.1f}")
        out.append(f"| {label} | " + " | ".join(entries) + " |")
    return "\n".join(out)


def interaction(with_path, without_path):
    runs = {path: seed_runs(path) for path in (with_path, without_path)}
    for path, cell_runs in runs.items():
        if not cell_runs:
            sys.exit(f"study_report: --interaction needs the runs CSV beside {path}")
    names = [path.rsplit("/", 1)[-1].removesuffix(".csv") for path in (with_path, without_path)]
    out = [f"#### {names[0]} against {names[1]}: the gain of α over α = 0, paired by seed", "",
           "| α | metric | gain with | gain without | difference | in SEMs |", "|---|---|---|---|---|---|"]
    alphas = sorted(a for a in set(runs[with_path]) & set(runs[without_path]) if a > 0)
    for alpha in alphas:
        for metric in ("MC", "CR"):
            gains = [paired_gains(runs[path], alpha, metric) for path in (with_path, without_path)]
            if min(len(g) for g in gains) < 2:
                continue
            means = [statistics.fmean(g) for g in gains]
            sems = [sem_of(g) for g in gains]
            sem = math.hypot(*sems)
            difference = means[0] - means[1]
            z = in_sems(difference, sem)
            out.append(f"| {alpha:g} | {metric} | {means[0]:+.1f} ± {sems[0]:.1f} ({len(gains[0])} seeds) | "
                       f"{means[1]:+.1f} ± {sems[1]:.1f} ({len(gains[1])} seeds) | {difference:+.1f} ± {sem:.1f} | "
                       f"{z:+.1f} |")
    return "\n".join(out) + "\n"


def main(args):
    if args and args[0] == "--interaction":
        if len(args) != 3:
            sys.exit("study_report: --interaction takes two cells, WITH.csv WITHOUT.csv")
        print(interaction(args[1], args[2]))
        return
    paths = [a for a in args if a != "--summary"]
    paths = paths or sorted(p for p in glob.glob("docs/data/study/*.csv") if not p.endswith("-runs.csv"))
    if not paths:
        sys.exit("study_report: no CSV given and none in docs/data/study/")
    print(summary(paths) if "--summary" in args else "\n".join(cell_report(p) for p in paths))


if __name__ == "__main__":
    main(sys.argv[1:])
