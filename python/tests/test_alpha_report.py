"""scripts/alpha_report.py: Kendall's W of the modules' alphas over runs, and its p-value."""

import importlib.util
import os
import subprocess
import sys

import numpy as np

import ffr

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "alpha_report.py")
FFR = os.environ.get("FFR_BINARY", os.path.join(os.path.dirname(ffr.__file__), "..", "..", "apps", "ffr"))
spec = importlib.util.spec_from_file_location("alpha_report", SCRIPT)
alpha_report = importlib.util.module_from_spec(spec)
spec.loader.exec_module(alpha_report)


def test_kendall_w_against_hand_values():
    # Rank totals 2, 5, 5 around their mean 4: S = 6, W = 12 S / (m^2 (n^3 - n)) = 72 / 96.
    assert alpha_report.kendall_w(np.array([[1, 2, 3], [1, 3, 2]])) == 0.75
    assert alpha_report.kendall_w(np.array([[1, 2, 3, 4]] * 5)) == 1.0
    np.testing.assert_array_equal(alpha_report.ranks(np.array([0.3, 0.1, 0.2])), [3, 1, 2])


def test_permutation_p_separates_agreement_from_noise():
    rng = np.random.default_rng(1)
    agreeing = np.array([np.arange(1, 13)] * 6)
    unrelated = np.array([rng.permutation(np.arange(1, 13)) for _ in range(6)])
    assert alpha_report.permutation_p(agreeing, permutations=2000) < 0.001
    assert alpha_report.permutation_p(unrelated, permutations=2000) > 0.05


def test_report_on_the_shipped_policy():
    policy = os.path.join(SOURCE, "data", "policies", "appo-r2t")
    out = subprocess.run([sys.executable, SCRIPT, policy, policy], capture_output=True, text=True,
                         env={**os.environ, "FFR": FFR})
    assert out.returncode == 0, out.stderr
    alphas = ffr.load_policy(policy).coordination
    mean_row = next(line for line in out.stdout.splitlines() if line.startswith("| mean α"))
    assert mean_row == "| mean α | " + " | ".join(f"{a:.3f}" for a in alphas) + " |"
    # Two copies of one run rank the modules identically.
    assert "Kendall's W 1.000" in out.stdout
    distance_row = next(line for line in out.stdout.splitlines() if line.startswith("| distance"))
    assert len(distance_row.split("|")) == 12 + 3


def test_a_missing_run_is_named(tmp_path):
    missing = str(tmp_path / "nothing")
    out = subprocess.run([sys.executable, SCRIPT, missing, missing], capture_output=True, text=True)
    assert out.returncode != 0 and "nothing" in out.stderr
