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
    # Module 0 causes every event: once per episode, first at step 1 in one of the two.
    assert [(r["causes_per_episode"], r["causes_first_at_step_le_2"]) for r in rows] == [("1.0", "0.5"), ("0.0", "0.0")]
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


def test_latches_counts_the_episodes_in_which_each_latch_gave_way_early(tmp_path):
    def broke(cause, other, step):
        return {"kind": "disintegration", "step": step, "cause": cause, "other": other}
    # 6 -> 7 breaks early in both episodes (twice in the first: counted once there);
    # 18 -> 13 in one; 3 -> 4 only after the start window, so it is not listed.
    record(tmp_path, "episode_000.json", [broke(6, 7, 1), broke(6, 7, 2), broke(18, 13, 1), broke(3, 4, 5)])
    record(tmp_path, "episode_001.json", [broke(6, 7, 1), event("collision", 1)])
    out = run(str(tmp_path), "--early", "2", "--latches")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[1].endswith("| 4")
    assert lines[-3].endswith("latches broken in steps <= 2 (cause -> other: episodes of 2)")
    assert lines[-2:] == ["6 -> 7: 2", "18 -> 13: 1"]
    # A break recorded without the other module is listed too, not a sorting error.
    record(tmp_path, "episode_002.json", [{"kind": "disintegration", "step": 1, "cause": 18}])
    out = run(str(tmp_path), "--latches")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[-3:] == ["6 -> 7: 2", "18 -> None: 1", "18 -> 13: 1"]
