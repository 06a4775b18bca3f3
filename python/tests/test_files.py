"""Shapes and episode records as numpy arrays, and missing files named."""

import json
import os
import subprocess

import numpy as np
import pytest

import ffr

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def test_generated_and_loaded_shapes_agree():
    generated = ffr.shapes.generate("rectangle", 12)
    loaded = ffr.shapes.load(os.path.join(SOURCE, "data", "shapes", "rectangle_12.json"))
    assert generated["positions"].shape == (12, 2) and len(generated["parents"]) == 12
    assert generated["parents"].count(-1) == 1
    np.testing.assert_allclose(generated["positions"], loaded["positions"], atol=1e-6)
    with pytest.raises(ValueError, match="modules"):
        ffr.shapes.generate("triangle", 3)
    with pytest.raises(FileNotFoundError, match="nowhere.json"):
        ffr.shapes.load("nowhere.json")


def test_an_episode_record_reads_as_arrays(tmp_path):
    record = {
        "task": "r2t", "seed": 4, "radius": 0.5, "dt": 0.1, "modules": 2,
        "goals": [[0, 0], [1, 0]], "target_parents": [-1, 0],
        "frames": [{"step": 0, "x": [0.0, 1.5], "y": [0.0, 0.0], "parents": [-1, -1], "terminated": []},
                   {"step": 1, "x": [0.0, 1.0], "y": [0.0, 0.0], "parents": [-1, 0], "terminated": [1]}],
        "events": [{"step": 1, "kind": "collision", "cause": 1, "other": 0}],
        "metrics": {"congruence": 100.0, "geometric": 1.0, "topological": 1.0, "average_time": 0.1,
                    "conflict_rate": 50.0, "completed": 2, "conflicts": 1, "steps": 1, "terminated": True},
    }
    path = tmp_path / "episode.json"
    path.write_text(json.dumps(record))
    episode = ffr.read_episode(str(path))
    assert episode["positions"].shape == (2, 2, 2)
    assert episode["parents"].tolist() == [[-1, -1], [-1, 0]]
    assert episode["terminated"].tolist() == [[False, False], [False, True]]
    assert episode["events"] == [{"step": 1, "kind": "collision", "cause": 1, "other": 0}]
    assert episode["metrics"]["conflicts"] == 1
    assert episode["velocities"] is None and episode["rewards"] is None  # an older record
    assert episode["controller"] == ""
    for frame, v in zip(record["frames"], (0.5, -0.25)):
        frame.update(vx=[v, 0.0], vy=[0.0, 1.0], reward=[v, 2.0], coordination=[0.1, 0.2])
    record["controller"] = "greedy"
    path.write_text(json.dumps(record))
    episode = ffr.read_episode(str(path))
    assert episode["controller"] == "greedy"
    assert episode["velocities"].shape == (2, 2, 2)
    assert episode["velocities"][1].tolist() == [[-0.25, 0.0], [0.0, 1.0]]
    assert episode["rewards"].tolist() == [[0.5, 2.0], [-0.25, 2.0]]
    assert episode["coordination"].shape == (2, 2)
    record["seed"] = 2.5
    path.write_text(json.dumps(record))
    with pytest.raises(ValueError, match="'seed' has the wrong type"):
        ffr.read_episode(str(path))
    with pytest.raises(FileNotFoundError):
        ffr.read_episode(str(tmp_path / "none.json"))
