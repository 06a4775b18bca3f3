"""What the report scripts (compare_report, study_report, study_runs, schelling_report,
holdout_report, generalist_report) share: SEMs, the difference of two table rows in units of
their combined SEM, the test-episode means of one run's evaluation file, and atomic CSV
writing."""
import csv
import json
import math
import os
import statistics


def sem_of(values):
    """The standard error of the mean of a sample (sample standard deviation over sqrt(n));
    0 for a single value."""
    return statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else 0.0


def in_sems(difference, sem):
    """A difference in units of its SEM (infinite, with the difference's sign, for SEM 0;
    0 when both are 0: two methods that are equal in every episode do not differ)."""
    if sem > 0:
        return difference / sem
    return 0.0 if difference == 0 else math.copysign(math.inf, difference)


def separation(a, b, metric, sem_column):
    """(b - a) in units of sqrt(SEM_a^2 + SEM_b^2) taken from `sem_column`, or None where
    either row lacks that SEM; and the difference b - a itself."""
    difference = float(b[metric]) - float(a[metric])
    sa, sb = a.get(sem_column), b.get(sem_column)
    if not sa or not sb:
        return None, difference
    return in_sems(difference, math.hypot(float(sa), float(sb))), difference


def episode_means(path):
    """The number of test episodes in an evaluation JSON (its "result" list) and their mean
    congruence, average time and conflict rate."""
    with open(path) as f:
        episodes = json.load(f)["result"]
    means = {key: statistics.fmean(e[key] for e in episodes) for key in ("congruence", "average_time", "conflict_rate")}
    return len(episodes), means


def write_csv(rows, path):
    """Writes a list of dicts (one key set) to `path` through a temporary file and a rename."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path + ".tmp", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    os.replace(path + ".tmp", path)
