"""scripts/study_report.py: the dilemma criterion in episode SEMs and in seed SEMs."""

import os
import subprocess
import sys

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "study_report.py")
SWEEP = "policy,alpha,abs_alpha,seeds,episodes,MC,MC_sem,AT,AT_sem,CR,CR_sem"
RUNS = "run,policy,alpha,seed,episodes,MC,AT,CR,alpha_final,abs_alpha_final\n"


def dilemma_line(cell):
    out = subprocess.run([sys.executable, SCRIPT, str(cell)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return next(line for line in out.stdout.splitlines() if line.startswith("- dilemma criterion"))


def test_seed_sems_come_from_the_runs_csv_beside_an_old_sweep(tmp_path):
    cell = tmp_path / "bounce-r2t-n12.csv"
    cell.write_text(SWEEP + "\nfixed-alpha,0,0,2,40,85,1,1,0,45,2\nfixed-alpha,0.5,0.5,2,40,95,1,1,0,35,2\n")
    # Seed SEMs: MC 80, 90 -> 5 and 95, 95 -> 0; CR 50, 40 -> 5 and 30, 40 -> 5.
    (tmp_path / "bounce-r2t-n12-runs.csv").write_text(
        RUNS + "a,fixed-alpha,0,1,20,80,1,50,0,0\nb,fixed-alpha,0,2,20,90,1,40,0,0\n"
        "c,fixed-alpha,0.5,1,20,95,1,30,0.5,0.5\nd,fixed-alpha,0.5,2,20,95,1,40,0.5,0.5\n")
    line = dilemma_line(cell)
    # MC +10 over hypot(1, 1) episode SEMs and hypot(5, 0) seed SEMs; CR -10 over hypot(2, 2) and hypot(5, 5).
    assert "α=0.5: MC +10.0 (+7.1 SEM; +2.0 seed SEM), CR -10.0 (-3.5 SEM; -1.4 seed SEM)" in line
    assert "**altruism pays** (MC gains, CR falls)" in line
    # Seed 1: MC 80 -> 95 higher, CR 50 -> 30 lower; seed 2: MC 90 -> 95 higher, CR 40 -> 40 not lower.
    assert "paired by seed: MC higher on 2/2, CR lower on 1/2" in line


def test_a_sweep_with_seed_sem_columns_uses_them(tmp_path):
    cell = tmp_path / "cell.csv"
    cell.write_text(SWEEP + ",MC_seed_sem,CR_seed_sem\n"
                    "fixed-alpha,0,0,8,160,85,1,1,0,45,2,3,4\nfixed-alpha,1,1,8,160,91,1,1,0,40,2,3,4\n")
    # MC +6 over hypot(3, 3); CR -5 over hypot(4, 4).
    line = dilemma_line(cell)
    assert "α=1: MC +6.0 (+4.2 SEM; +1.4 seed SEM), CR -5.0 (-1.8 SEM; -0.9 seed SEM)" in line
    assert "paired by seed" not in line, "no runs CSV, nothing to pair"


def test_without_seed_sems_the_seed_column_says_so(tmp_path):
    cell = tmp_path / "cell.csv"
    cell.write_text(SWEEP + "\nfixed-alpha,0,0,1,20,85,1,1,0,45,2\nfixed-alpha,1,1,1,20,91,1,1,0,40,2\n")
    assert "α=1: MC +6.0 (+4.2 SEM; – seed SEM)" in dilemma_line(cell)


def test_interaction_compares_the_paired_gains_of_two_presets(tmp_path):
    sweep = SWEEP + "\nfixed-alpha,0,0,2,40,85,1,1,0,45,2\nfixed-alpha,1,1,2,40,95,1,1,0,35,2\n"
    for name, rows in (("bounce", "a,fixed-alpha,0,1,20,90,1,60,0,0\nb,fixed-alpha,0,2,20,90,1,50,0,0\n"
                                  "c,fixed-alpha,1,1,20,90,1,40,1,1\nd,fixed-alpha,1,2,20,92,1,34,1,1\n"),
                       ("paper", "a,fixed-alpha,0,1,20,90,1,50,0,0\nb,fixed-alpha,0,2,20,90,1,50,0,0\n"
                                 "c,fixed-alpha,1,1,20,90,1,52,1,1\nd,fixed-alpha,1,2,20,90,1,46,1,1\n")):
        (tmp_path / f"{name}.csv").write_text(sweep)
        (tmp_path / f"{name}-runs.csv").write_text(RUNS + rows)
    out = subprocess.run([sys.executable, SCRIPT, "--interaction", str(tmp_path / "bounce.csv"),
                          str(tmp_path / "paper.csv")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    # CR gains: bounce -20, -16 (mean -18, SEM 2); paper +2, -4 (mean -1, SEM 3); -17 over hypot(2, 3) = 3.6.
    assert "| 1 | CR | -18.0 ± 2.0 (2 seeds) | -1.0 ± 3.0 (2 seeds) | -17.0 ± 3.6 | -4.7 |" in out.stdout
    # MC gains: bounce 0, +2 (mean +1, SEM 1); paper 0, 0 (SEM 0).
    assert "| 1 | MC | +1.0 ± 1.0 (2 seeds) | +0.0 ± 0.0 (2 seeds) | +1.0 ± 1.0 | +1.0 |" in out.stdout
    missing = subprocess.run([sys.executable, SCRIPT, "--interaction", str(tmp_path / "bounce.csv"),
                              str(tmp_path / "none.csv")], capture_output=True, text=True)
    assert missing.returncode != 0 and "runs CSV beside" in missing.stderr
