"""load_policy: the shipped APPO policy acts from Python as it does in ``ffr eval``."""

import csv
import os
import subprocess

import numpy as np
import pytest

import ffr

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
POLICY = os.path.join(SOURCE, "data", "policies", "appo-r2t")
FFR = os.environ.get("FFR_BINARY", os.path.join(os.path.dirname(ffr.__file__), "..", "..", "apps", "ffr"))


def test_the_policy_describes_itself_and_acts_on_arrays_and_dicts():
    policy = ffr.load_policy(POLICY)
    assert policy.algorithm == "appo" and policy.task == "r2t" and policy.trained_modules == 12
    assert policy.base in ("none", "greedy")
    assert policy.coordination.shape == (12,) and np.all(np.abs(policy.coordination) <= 1)
    env = ffr.ParallelEnv(task="r2t", modules=12, seed=1)
    observations, _ = env.reset(seed=2)
    array = policy.act(env.state())
    assert array.shape == (12, 3) and array.dtype == np.float32
    assert np.all(np.abs(array) <= 1)
    as_dict = policy.act(observations)
    for i, agent in enumerate(env.possible_agents):
        np.testing.assert_allclose(as_dict[agent], array[i], atol=1e-6)
    np.testing.assert_array_equal(policy.act(env.state()), array)
    batch = policy.act(np.stack([env.state()] * 3))
    assert batch.shape == (3, 12, 3)
    np.testing.assert_allclose(batch[2], array, atol=1e-6)
    policy.begin_episode(5)
    sampled = policy.act(env.state(), deterministic=False)
    assert not np.allclose(sampled, array) and np.all(np.abs(sampled) <= 1)
    policy.begin_episode(5)
    np.testing.assert_array_equal(policy.act(env.state(), deterministic=False), sampled)


def _plays_the_episodes_of(policy, expected, modules, seed):
    """Plays BatchEnv world 0's episodes with `policy`; each must end as the CSV row says."""
    env = ffr.BatchEnv(task="r2t", worlds=1, modules=modules, threads=1, seed=seed)
    for episode, row in enumerate(expected):
        observations = env.reset(round=episode)
        while True:
            env.step(policy.act(observations))
            if env.dones[0]:
                break
        metrics = env.final_metrics(0)
        assert (metrics["steps"], metrics["conflicts"]) == (int(row["steps"]), int(row["conflicts"]))
        assert metrics["congruence"] == pytest.approx(float(row["congruence"]), abs=1e-3)


def test_an_episode_driven_from_python_scores_as_ffr_eval(tmp_path):
    # BatchEnv's world 0 plays episode e of seed S as ffr eval's episode e does.
    out = tmp_path / "eval"
    subprocess.run([FFR, "eval", "--policy", POLICY, "--episodes", "2", "--seed", "3", "--deterministic",
                    "--out", str(out)], check=True, capture_output=True)
    with open(out / "metrics.csv") as f:
        expected = list(csv.DictReader(f))
    _plays_the_episodes_of(ffr.load_policy(POLICY), expected, modules=12, seed=3)


def test_an_untrained_residual_policy_plays_greedys_episodes(tmp_path):
    # One iteration that trains only the critics leaves the residual actor at zero, so the
    # policy is the greedy law (learn.base = greedy) and plays greedy's episodes exactly.
    run, greedy = tmp_path / "residual", tmp_path / "greedy"
    subprocess.run([FFR, "train", "--algo", "ippo1", "--base", "greedy", "--task", "r2t", "--modules", "6",
                    "--steps", "1", "--set", "learn.critic_warmup=1", "--set", "learn.worlds=2",
                    "--set", "learn.env_threads=1", "--out", str(run)], check=True, capture_output=True)
    subprocess.run([FFR, "rollout", "--controller", "greedy", "--task", "r2t", "--modules", "6", "--episodes", "2",
                    "--seed", "3", "--out", str(greedy)], check=True, capture_output=True)
    with open(greedy / "metrics.csv") as f:
        expected = list(csv.DictReader(f))
    policy = ffr.load_policy(str(run))
    assert policy.base == "greedy"
    _plays_the_episodes_of(policy, expected, modules=6, seed=3)


def test_bad_policies_and_observations_raise_with_the_clis_message(tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere"):
        ffr.load_policy(tmp_path / "nowhere")
    corrupt = tmp_path / "checkpoint.pt"
    corrupt.write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="checkpoint.pt"):
        ffr.load_policy(corrupt)
    policy = ffr.load_policy(POLICY)
    with pytest.raises(ValueError, match="observation size"):
        policy.act(np.zeros((12, 5), dtype=np.float32))
    with pytest.raises(ValueError, match="begin_episode"):
        policy.act(np.zeros((6, policy.observation_size), dtype=np.float32))
    with pytest.raises(ValueError, match="unknown agent"):
        policy.act({"robot": np.zeros(policy.observation_size, dtype=np.float32)})
    policy.begin_episode(0, modules=6)
    assert policy.modules == 6 and policy.act({}) == {}
    assert policy.act(np.zeros((6, policy.observation_size), dtype=np.float32)).shape == (6, 3)
