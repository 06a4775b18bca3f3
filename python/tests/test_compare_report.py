"""scripts/compare_report.py: two methods of a compare table in units of the combined SEM."""

import json
import os
import subprocess
import sys

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "compare_report.py")
HEADER = ("task,method,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,coordination,planning_cpu_seconds,"
          "makespan,solved,MC_seed_sem,CR_seed_sem\n")


def report(tmp_path, rows, *methods):
    table = tmp_path / "table.csv"
    table.write_text(HEADER + "".join(rows))
    return subprocess.run([sys.executable, SCRIPT, str(table), *methods], capture_output=True, text=True)


def test_separations_by_episode_and_seed_sem(tmp_path):
    # MC: +5 over hypot(3, 4) = 5 episode SEMs, hypot(6, 8) = 10 seed SEMs. CR: -2 over hypot(1, 1).
    out = report(tmp_path, ["r2t,ippo1,90,3,1,0,40,1,60,3,,,,,6,1\n",
                            "r2t,appo,95,4,1,0,38,1,60,3,0.2,,,,8,1\n",
                            "r2t,greedy,100,0,1,0,1,0.5,20,1,,,,,,\n"])
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[2] == "| r2t | MC | 90.0 | 95.0 | +5.0 | +1.00 | +0.50 |"
    assert lines[3] == "| r2t | CR | 40.0 | 38.0 | -2.0 | -1.41 | -1.41 |"
    against_greedy = report(tmp_path, ["r2t,appo,95,4,1,0,38,1,60,3,0.2,,,,8,1\n",
                                       "r2t,greedy,100,0,1,0,1,0.5,20,1,,,,,,\n"], "appo", "greedy")
    assert against_greedy.stdout.splitlines()[2].endswith("| +1.25 | - |"), "greedy has no seed SEM"


def test_a_missing_method_is_named(tmp_path):
    out = report(tmp_path, ["r2t,appo,95,4,1,0,38,1,60,3,0.2,,,,8,1\n"], "appo", "ippo2")
    assert out.returncode != 0 and out.stdout == ""
    assert "no row for appo or ippo2 on r2t" in out.stderr


def test_per_seed_means_of_a_compare_folder(tmp_path):
    evaluations = tmp_path / "evaluations"
    evaluations.mkdir()
    episodes = {("appo", "r2t", 2): [(90, 1.0, 40), (100, 1.5, 50)], ("appo", "r2t", 10): [(80, 2.0, 20)],
                ("ippo1", "r2t", 1): [(70, 1.0, 60), (80, 1.0, 70), (90, 1.3, 80)]}
    for (method, task, seed), values in episodes.items():
        result = [{"congruence": mc, "average_time": at, "conflict_rate": cr} for mc, at, cr in values]
        (evaluations / f"{method}-{task}-s{seed}-compare.json").write_text(json.dumps({"result": result}))
    out = subprocess.run([sys.executable, SCRIPT, "--per-seed", str(tmp_path)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    # Seeds in numeric order (2 before 10), each its own episodes' mean.
    assert lines[2] == "| r2t | appo | 2,10 | 95.0 80.0 | 1.25 2.00 | 45.0 20.0 |"
    assert lines[3] == "| r2t | ippo1 | 1 | 80.0 | 1.10 | 70.0 |"


def test_per_seed_names_a_folder_without_evaluations(tmp_path):
    out = subprocess.run([sys.executable, SCRIPT, "--per-seed", str(tmp_path)], capture_output=True, text=True)
    assert out.returncode != 0 and "has no evaluations/ folder" in out.stderr


def test_equal_figures_with_no_spread_do_not_differ(tmp_path):
    # Both methods build every shape in every episode: MC 100 with SEM 0 is 0 SEMs apart.
    out = report(tmp_path, ["r2t,ippo1,100,0,1,0,4,1,100,5,,,,,0,2\n",
                            "r2t,appo,100,0,1,0,1,0.5,100,5,0.2,,,,0,0.5\n",
                            "r2t,greedy,100,0,1,0,1,0.5,20,1,,,,,,\n"])
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[2] == "| r2t | MC | 100.0 | 100.0 | +0.0 | +0.00 | +0.00 |"


def test_help_prints_the_usage_and_succeeds():
    out = subprocess.run([sys.executable, SCRIPT, "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stderr == ""
    assert "scripts/compare_report.py TABLE.csv [FIRST SECOND]" in out.stdout
