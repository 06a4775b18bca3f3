"""scripts/holdout_report.py and scripts/generalist_report.py: means over the held-out pairs
and over seeds, the targets against greedy, and their refusals."""

import csv
import json
import os
import subprocess
import sys

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPTS = os.path.join(SOURCE, "scripts")
MANIFEST = os.path.join(SOURCE, "data", "tasks", "holdout", "holdout.json")


def summary(mc, at, cr, episodes=20):
    return {"MC": {"mean": mc, "sem": 1.0}, "AT": {"mean": at, "sem": 0.1}, "CR": {"mean": cr, "sem": 2.0},
            "episodes": episodes, "seeds": 1}


def write_pairs(folder, values):
    """One summary per held-out pair; `values(k)` gives pair k's (MC, AT, CR)."""
    for k in range(50):
        (folder / f"{k:02d}").mkdir(parents=True)
        (folder / f"{k:02d}" / "summary.json").write_text(json.dumps(summary(*values(k))))


def run(script, *args):
    return subprocess.run([sys.executable, os.path.join(SCRIPTS, script), *args], capture_output=True, text=True,
                          cwd=SOURCE)


def test_holdout_means_over_pairs_and_seeds(tmp_path):
    # Seed 1: MC 90 everywhere, seed 2: 100; CR 10 and 20. Pairs 0-17 have N 8-16.
    write_pairs(tmp_path / "s1", lambda k: (90.0, 1.0, 10.0))
    write_pairs(tmp_path / "s2", lambda k: (100.0, 2.0, 20.0))
    out_csv = tmp_path / "out.csv"
    out = run("holdout_report.py", str(tmp_path / "s1"), str(tmp_path / "s2"), "--manifest", MANIFEST,
              "--out", str(out_csv))
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    # Over the pairs every pair is 95 / 1.5 / 15 (SEM 0); over the seeds the SEM is 5.
    assert lines[2] == "| 50 | 8–32 | 95.0 ± 0.0 [5.0] | 1.50 | 15.0 ± 0.0 [5.0] | 0 |"
    assert lines[3].startswith("| 18 | 8–16 |")
    rows = list(csv.DictReader(open(out_csv)))
    assert len(rows) == 50 and rows[0]["pair"] == "holdout-00" and rows[0]["modules"] == "8"
    assert float(rows[0]["MC"]) == 95.0 and float(rows[0]["MC_sem"]) == 5.0 and rows[0]["seeds"] == "2"


def test_holdout_one_folder_keeps_episode_sems_and_names_a_missing_pair(tmp_path):
    write_pairs(tmp_path / "g", lambda k: (100.0 if k % 2 else 80.0, 1.0, 5.0))
    out = run("holdout_report.py", str(tmp_path / "g"), "--manifest", MANIFEST, "--beside", str(tmp_path / "g"))
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[2] == ("| 50 | 8–32 | 90.0 ± 1.4 | 1.00 | 5.0 ± 0.0 | 25 | "
                                          "90.0 / 1.00 / 5.0 |")
    os.remove(tmp_path / "g" / "07" / "summary.json")
    missing = run("holdout_report.py", str(tmp_path / "g"), "--manifest", MANIFEST)
    assert missing.returncode != 0 and "07" in missing.stderr and "missing" in missing.stderr


def test_generalist_targets_against_greedy_on_the_same_episodes(tmp_path):
    for seed, (mc, cr) in {1: (96.0, 4.0), 2: (94.0, 8.0)}.items():
        case = tmp_path / f"s{seed}" / "r2a-n12"
        case.mkdir(parents=True)
        (case / "summary.json").write_text(json.dumps(summary(mc, 1.2, cr)))
        (case / "settings.json").write_text(json.dumps({"beside": {"controller": "greedy",
                                                                   "summary": summary(100.0, 1.0, 5.0)}}))
    out = run("generalist_report.py", str(tmp_path), "--out", str(tmp_path / "named.csv"))
    assert out.returncode == 0, out.stderr
    # MC 95 (floor 95: met), CR 6 against greedy's 5: not met; seed SEM 1 and 2.
    assert out.stdout.splitlines()[2] == ("| 12 | r2a | 95.0 ± 1.0 [1.0] | 1.20 | 6.0 ± 2.0 [2.0] | "
                                          "100.0 / 1.00 / 5.0 | met | **not met** |")
    (tmp_path / "s1" / "r2a-n12" / "settings.json").write_text("{}")
    alone = run("generalist_report.py", str(tmp_path))
    assert alone.returncode != 0 and "no greedy beside it" in alone.stderr


def test_generalist_learning_curve_averages_the_last_ten_iterations_over_runs(tmp_path):
    header = "iteration,agent_steps,MC,CR,AT,alpha_mean\n"
    for name, offset in (("a", 0.0), ("b", 2.0)):
        rows = [f"{i},{i * 100000},{90 + offset},{20 + offset},{1.0 + i / 10},{i / 100}\n" for i in range(1, 21)]
        (tmp_path / name).mkdir()
        (tmp_path / name / "metrics.csv").write_text(header + "".join(rows))
    out = run("generalist_report.py", "--curve", str(tmp_path / "a"), str(tmp_path / "b"))
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    # At 1M: iterations 1-10 (AT 1.1-2.0, mean 1.55; alpha 0.055), MC (90 + 92) / 2; 2M: 11-20.
    assert lines[2] == "| 0.5M | 91.0 | 21.0 | 1.30 | 0.03 |"
    assert lines[3] == "| 1M | 91.0 | 21.0 | 1.55 | 0.06 |"
    assert lines[4] == "| 2M | 91.0 | 21.0 | 2.55 | 0.15 |"
    assert len(lines) == 5, "no run reached 4M"


def write_analysis(path, policy_mc=96.0, holdout_mc=95.5):
    """An analyze-generalize CSV: the policy at `policy_mc` and CR 1 everywhere, greedy at MC 99 and CR 2."""
    header = ("train_task,test_task,modules,on_task,controller,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,"
              "MC_seed_sem,CR_seed_sem\n")
    lines = []
    cells = [(t, n) for n in ("12", "20") for t in ("r2t", "r2a", "r2phi")] + [("random", "48")]
    for task, n in cells + [("holdout", "8-32")]:
        mc = holdout_mc if task == "holdout" else policy_mc
        lines.append(f"random,{task},{n},0,policy,{mc},0.5,1.0,0.1,1.0,0.2,60,3,0.3,0.1\n")
        lines.append(f"random,{task},{n},0,greedy,99,0,1.0,0.1,2.0,0.2,20,1,,\n")
    path.write_text(header + "".join(lines))


def write_specialists(path, mc):
    path.write_text("task,method,MC,MC_sem\n" + "".join(f"{t},appo,{mc},0\n" for t in ("r2t", "r2a", "r2phi")))


def test_generalist_checks_count_the_21(tmp_path):
    write_analysis(tmp_path / "a.csv")
    write_specialists(tmp_path / "s12.csv", 97.0)  # within 2 of 96
    write_specialists(tmp_path / "s20.csv", 99.0)  # 3 above 96: missed
    out = run("generalist_report.py", "--checks", str(tmp_path / "a.csv"), "--specialists",
              f"{tmp_path / 's12.csv'}:12", f"{tmp_path / 's20.csv'}:20")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[-1] == "18 of 21 checks met"
    assert "| r2a N=20 MC within 2 of the specialist | **not met** | 96.0 against 99.0 |" in out.stdout
    assert "| random N=48 MC within 5 of greedy | met | 96.0 against 99.0 |" in out.stdout
    write_analysis(tmp_path / "b.csv", policy_mc=93.0, holdout_mc=94.9)
    out = run("generalist_report.py", "--checks", str(tmp_path / "b.csv"), "--specialists",
              f"{tmp_path / 's12.csv'}:12", f"{tmp_path / 's20.csv'}:20")
    # MC 93: the six MC >= 95 checks, the held-out MC, N = 48 (6 below greedy) and every specialist check fail.
    assert out.stdout.splitlines()[-1] == "7 of 21 checks met", out.stdout


def test_generalist_checks_refuse_missing_rows_and_specialists(tmp_path):
    write_analysis(tmp_path / "a.csv")
    out = run("generalist_report.py", "--checks", str(tmp_path / "a.csv"))
    assert out.returncode != 0 and "--specialists" in out.stderr
    (tmp_path / "short.csv").write_text((tmp_path / "a.csv").read_text().split("random,random")[0])
    write_specialists(tmp_path / "s.csv", 97.0)
    out = run("generalist_report.py", "--checks", str(tmp_path / "short.csv"), "--specialists",
              f"{tmp_path / 's.csv'}:12", f"{tmp_path / 's.csv'}:20")
    assert out.returncode != 0 and "no policy row for random at N = 48" in out.stderr
    out = run("generalist_report.py", "--checks", str(tmp_path / "a.csv"), "--specialists",
              f"{tmp_path / 's.csv'}:12", f"{tmp_path / 's.csv'}:32")
    assert out.returncode != 0 and "CSV:N with N 12 or 20" in out.stderr
