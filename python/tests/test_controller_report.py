"""scripts/controller_report.py: the controller study's targets against greedy's row."""

import os
import subprocess
import sys

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "controller_report.py")
HEADER = ("task,method,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,coordination,planning_cpu_seconds,"
          "makespan,solved,MC_seed_sem,CR_seed_sem\n")
GREEDY = "r2t,greedy,100,0,1.0,0,10,1,20,1,,,,,,\n"


def run(tmp_path, rows, *args):
    table = tmp_path / "table.csv"
    table.write_text(HEADER + "".join(rows))
    return subprocess.run([sys.executable, SCRIPT, str(table), *args], capture_output=True, text=True)


def test_the_targets_at_small_and_large_n(tmp_path):
    # Greedy: MC 100, AT 1.0, CR 10. At N = 12 the ceilings are CR 6 and AT 1.1, the floor MC 99.
    row = "r2t,appo,99.5,0.2,1.05,0.01,6.0,0.5,100,5,0.2,,,,0.3,0.4\n"
    small = run(tmp_path, [row, GREEDY], "--modules", "12")
    assert small.returncode == 0, small.stderr
    assert small.stdout.splitlines()[2] == ("| table | r2t | appo | 99.5 ± 0.2 [0.3] | 1.05 ± 0.01 | 6.0 ± 0.5 [0.4] | "
                                            "100.0 / 1.00 / 10.0 | met | met | met |")
    # At N = 64: MC >= 100, CR <= 5, AT <= 1.0: none of the three.
    large = run(tmp_path, [row, GREEDY], "--modules", "64")
    assert large.stdout.splitlines()[2].endswith("| **not met** | **not met** | **not met** |")


def test_a_miss_that_prints_as_a_tie_shows_its_exact_figures(tmp_path):
    # At N = 32 the MC floor is greedy's 100: 99.97 prints as 100.0 but misses it. CR 5.04
    # prints as the ceiling 5.0 and misses it too; AT 0.9 is plainly within 1.0.
    row = "r2t,appo,99.97,0.02,0.9,0.01,5.04,0.5,100,5,0.2,,,,0.03,0.4\n"
    out = run(tmp_path, [row, GREEDY], "--modules", "32")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[2].endswith(
        "| **not met** (99.970 against 100.000) | **not met** (5.040 against 5.000) | met |")


def test_the_tuning_score_counts_targets_and_averages_cr(tmp_path):
    rows = ["r2t,appo,100,0,0.9,0,2,1,20,1,0.1,,,,,\n", GREEDY,
            "r2a,appo,90,1,0.9,0,8,1,20,1,0.1,,,,,\n", "r2a,greedy,100,0,1.0,0,10,1,20,1,,,,,,\n"]
    out = run(tmp_path, rows, "--modules", "12", "--score", "appo")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[2].endswith("| 4 of 6 | 5.00 |"), "r2a misses MC and CR"


def test_the_difference_of_two_tables_in_episode_and_seed_sems(tmp_path):
    first = tmp_path / "first.csv"
    first.write_text(HEADER + "r2t,appo,99,0.3,1.00,0.01,6.0,0.3,100,5,0.2,,,,0.3,0.4\n" + GREEDY)
    # CR +2.0: episode SEMs 0.3 and 0.4 combine to 0.5 (+4.0), seed SEMs 0.4 and 0.3 to 0.5.
    # MC +1.0 over sqrt(0.3² + 0.4²) = 0.5 episodes (+2.0) and 0.3, 0.4 seeds; AT has no seed SEM.
    second = tmp_path / "second.csv"
    second.write_text(HEADER + "r2t,appo,100,0.4,0.90,0.02,8.0,0.4,100,5,0.2,,,,0.4,0.3\n" + GREEDY)
    out = subprocess.run([sys.executable, SCRIPT, str(first), str(second), "--diff", "appo"], capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[2] == "| r2t | +1.0 (+2.0) [+2.0] | -0.10 (-4.5) | +2.0 (+4.0) [+4.0] |"
    one = subprocess.run([sys.executable, SCRIPT, str(first), "--diff", "appo"], capture_output=True, text=True)
    assert one.returncode != 0 and "--diff compares two tables, got 1" in one.stderr


def test_a_table_without_greedy_is_named(tmp_path):
    out = run(tmp_path, ["r2t,appo,100,0,0.9,0,2,1,20,1,0.1,,,,,\n"], "--modules", "12")
    assert out.returncode != 0 and "no greedy row for r2t" in out.stderr


def test_a_table_with_the_seed_sem_of_at_prints_it_at_at_s_precision(tmp_path):
    # Tables written since AT_seed_sem exists end in it; the older ones above do not.
    table = tmp_path / "table.csv"
    table.write_text(HEADER.rstrip("\n") + ",AT_seed_sem\n" + "r2t,appo,100,0,1.478,0.003,8.7,0.3,100,5,0.3,,,,0,0.6,0.014\n"
                     + "r2t,greedy,100,0,1.490,0.002,22.2,0.7,20,1,,,,,,,\n")
    out = subprocess.run([sys.executable, SCRIPT, str(table), "--modules", "64"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[2] == ("| table | r2t | appo | 100.0 ± 0.0 [0.0] | 1.48 ± 0.00 [0.01] | 8.7 ± 0.3 [0.6] | "
                                          "100.0 / 1.49 / 22.2 | met | met | met |")
