"""scripts/conflict_kinds.py: events counted by kind and by step from episode records, and its
refusals."""

import csv
import json
import os
import subprocess
import sys

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "conflict_kinds.py")


def record(folder, name, events):
    (folder / "episodes").mkdir(parents=True, exist_ok=True)
    (folder / "episodes" / name).write_text(json.dumps({"events": events}))


def event(kind, step):
    return {"kind": kind, "step": step, "cause": 0, "other": 1}


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def test_counts_by_kind_and_early_breaks(tmp_path):
    record(tmp_path / "a", "episode_000.json", [event("disintegration", 1), event("disintegration", 2),
                                               event("collision", 1), event("disintegration", 3)])
    record(tmp_path / "a", "episode_001.json", [event("closure", 9)])
    record(tmp_path / "b", "episode_000.json", [])
    out_csv = tmp_path / "kinds.csv"
    out = run(str(tmp_path / "a"), str(tmp_path / "b"), "--early", "2", "--csv", str(out_csv))
    assert out.returncode == 0, out.stderr
    rows = list(csv.DictReader(open(out_csv)))
    assert [(r["episodes"], r["collision"], r["disintegration"], r["closure"], r["disintegration_step_le_2"])
            for r in rows] == [("2", "1", "3", "1", "2"), ("1", "0", "0", "0", "0")]
    # A wider start window takes in the third-step break.
    out = run(str(tmp_path / "a"), "--early", "3")
    assert out.stdout.splitlines()[1].endswith("| 3")


def test_refuses_folders_without_records_and_bad_files(tmp_path):
    out = run(str(tmp_path))
    assert out.returncode != 0 and "holds no episode records" in out.stderr
    (tmp_path / "episodes").mkdir()
    (tmp_path / "episodes" / "episode_000.json").write_text("{not json")
    out = run(str(tmp_path))
    assert out.returncode != 0 and "is not an episode record" in out.stderr
    out = run(str(tmp_path), "--early", "0")
    assert out.returncode != 0 and "--early" in out.stderr
