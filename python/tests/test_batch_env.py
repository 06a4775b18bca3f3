"""BatchEnv: numpy views of ffr's buffers (no copy), the same worlds whatever the thread
count, episodes that end and restart, and bad actions that raise."""

import os

import numpy as np
import pytest

import ffr

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def test_arrays_view_the_buffers_without_copying():
    env = ffr.BatchEnv(task="r2t", worlds=4, modules=6, threads=2, seed=0)
    observations = env.reset()
    assert observations.shape == (4, 6, env.observation_size) and observations.dtype == np.float32
    assert env.rewards.shape == (4, 6) and env.dones.shape == (4,)
    assert not observations.flags.writeable and not observations.flags.owndata
    before = observations.copy()
    env.step(np.full((4, 6, 3), 0.5, dtype=np.float32))
    assert not np.array_equal(before, observations), "the view changes in place at each step"
    assert env.step(np.zeros((4, 6, 3), dtype=np.float32)) is observations


def test_results_are_the_same_on_one_and_two_threads():
    rng = np.random.default_rng(3)
    actions = rng.uniform(-1, 1, size=(30, 5, 6, 3)).astype(np.float32)
    runs = []
    for threads in (1, 2):
        env = ffr.BatchEnv(task="r2t", worlds=5, modules=6, threads=threads, seed=9)
        env.reset()
        rewards = []
        for a in actions:
            env.step(a)
            rewards.append(env.rewards.copy())
        runs.append((env.observations.copy(), np.array(rewards)))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])


def test_finished_worlds_report_their_metrics_and_restart():
    env = ffr.BatchEnv(task="r2t", worlds=2, modules=6, threads=1, seed=1, overrides={"episode.t_max": 3})
    env.reset()
    still = np.zeros((2, 6, 3), dtype=np.float32)
    for _ in range(3):
        env.step(still)
    assert env.dones.tolist() == [1, 1] and env.truncations.tolist() == [1, 1]
    assert env.episodes_finished == 2
    assert env.final_metrics(0)["steps"] == 3
    env.step(still)
    assert env.dones.tolist() == [0, 0]
    with pytest.raises(ValueError, match="world 2"):
        env.final_metrics(2)


def test_bad_actions_and_sizes_raise():
    env = ffr.BatchEnv(task="r2t", worlds=2, modules=6, threads=1, seed=1)
    env.reset()
    before = env.observations.copy()
    with pytest.raises(ValueError, match=r"shape \(2, 6, 3\)"):
        env.step(np.zeros((2, 6, 2), dtype=np.float32))
    bad = np.zeros((2, 6, 3), dtype=np.float32)
    bad[1, 2, 0] = np.inf
    with pytest.raises(ValueError, match="finite"):
        env.step(bad)
    np.testing.assert_array_equal(before, env.observations)
    with pytest.raises(ValueError, match="worlds"):
        ffr.BatchEnv(task="r2t", worlds=0, modules=6)


def test_active_drops_for_stopped_modules_until_their_world_restarts():
    # The shipped APPO policy brings r2t's modules to their slots, where the protocol stops them.
    policy = ffr.load_policy(os.path.join(SOURCE, "data", "policies", "appo-r2t"))
    env = ffr.BatchEnv(task="r2t", worlds=3, modules=12, threads=2, seed=4)
    env.reset()
    assert env.active.shape == (3, 12) and env.active.all()
    previous, stopped_seen, restarts = env.active.copy(), False, 0
    for _ in range(150):
        env.step(policy.act(env.observations))
        for b in range(3):
            if env.dones[b]:
                assert env.active[b].all(), "a restarted world's modules all act"
                restarts += 1
            else:
                assert not np.any(env.active[b] > previous[b]), "a stopped module stays stopped"
                stopped_seen |= bool(np.any(env.active[b] < previous[b]))
        previous = env.active.copy()
    assert stopped_seen and restarts > 0


def test_worlds_of_several_module_counts_are_padded_and_the_padding_never_acts():
    env = ffr.BatchEnv(task="random", worlds=3, modules=6, threads=1, seed=2, overrides={"task.modules_max": 10})
    observations = env.reset()
    assert env.modules == 10 and observations.shape == (3, 10, env.observation_size)
    rng = np.random.default_rng(1)
    for _ in range(5):
        env.step(rng.uniform(-1, 1, size=(3, 10, 3)).astype(np.float32))
        for world, n in enumerate((6, 8, 10)):
            assert env.active[world, :n].any() and not env.active[world, n:].any()
            assert not observations[world, n:].any() and not env.rewards[world, n:].any()
