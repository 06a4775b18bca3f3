"""scripts/schelling_report.py: the per-k gain from defecting, and two diagrams' difference."""

import os
import subprocess
import sys

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "schelling_report.py")
HEADER = ("k,cooperate_mean,cooperate_sem,defect_mean,defect_sem,defect_gain_mean,defect_gain_sem,"
          "cooperate_seed_sem,defect_seed_sem,defect_gain_seed_sem,episodes,seeds\n")


def run(*paths):
    return subprocess.run([sys.executable, SCRIPT, *map(str, paths)], capture_output=True, text=True)


def test_gain_and_difference_in_seed_sems(tmp_path):
    with_ = tmp_path / "bounce.csv"
    without = tmp_path / "paper.csv"
    with_.write_text(HEADER + "0,-1.5,0.1,-1.0,0.1,0.5,0.05,0.4,0.3,0.1,400,8\n")
    without.write_text(HEADER + "0,-1.3,0.1,-1.2,0.1,0.1,0.05,0.4,0.3,0.075,400,8\n")
    out = run(with_, without)
    assert out.returncode == 0, out.stderr
    # Gains 0.5 / 0.1 = +5.0 and 0.1 / 0.075 = +1.3; difference 0.4 over hypot(0.1, 0.075) = 0.125: +3.2.
    assert "| 0 | -1.50 / -1.00 | +0.50 ± 0.10 (+5.0) | -1.30 / -1.20 | +0.10 ± 0.07 (+1.3) | +0.40 ± 0.12 (+3.2) |" \
        in out.stdout


def test_a_one_seed_diagram_is_refused_by_name(tmp_path):
    one = tmp_path / "one.csv"
    one.write_text(HEADER + "0,-1.5,0.1,-1.0,0.1,0.5,0.05,,,,50,1\n")
    out = run(one)
    assert out.returncode != 0 and "one.csv" in out.stderr and "no seed SEMs" in out.stderr
