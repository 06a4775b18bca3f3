"""ParallelEnv against PettingZoo's documented Parallel API contract (PettingZoo itself is
not packaged for Debian): names, dict keys, dtypes and shapes, agent removal, seeding,
truncation at T_max, and bad input that raises and leaves the episode as it was."""

import numpy as np
import pytest

import ffr


def still(env):
    return {a: np.zeros(3, dtype=np.float32) for a in env.agents}


def play(env, seed, policy, steps=10_000):
    observations, _ = env.reset(seed=seed)
    trace = [np.stack([observations[a] for a in env.possible_agents])]
    for _ in range(steps):
        if not env.agents:
            break
        observations, rewards, _, _, _ = env.step(policy(env))
        trace.append(np.array([rewards[a] for a in sorted(rewards)]))
    return trace


def test_agents_spaces_and_reset_follow_the_api():
    env = ffr.ParallelEnv(task="r2t", modules=6, seed=1)
    assert env.possible_agents == [f"module_{i}" for i in range(6)]
    assert env.agents == []
    observations, infos = env.reset(seed=3)
    assert env.agents == env.possible_agents and env.num_agents == 6 and env.max_num_agents == 6
    assert set(observations) == set(env.agents) and set(infos) == set(env.agents)
    space = env.observation_space("module_0")
    size = space.shape[0]
    assert space.shape == (size,) and size > 13 and (size - 13) % 8 == 0  # SPEC §3: 13 + 8K
    for a in env.agents:
        assert observations[a].dtype == np.float32 and observations[a].shape == space.shape
    action_space = env.action_space("module_3")
    assert action_space.shape == (3,) and action_space.dtype == np.float32
    assert np.all(action_space.low == -1) and np.all(action_space.high == 1)
    assert action_space.contains(action_space.sample())
    with pytest.raises(ValueError):
        env.observation_space("module_6")


def test_step_returns_five_dicts_keyed_by_the_acting_agents():
    env = ffr.ParallelEnv(task="r2t", modules=6, seed=1)
    env.reset(seed=3)
    result = env.step(still(env))
    assert len(result) == 5
    for d in result:
        assert set(d) == set(env.possible_agents)
    observations, rewards, terminations, truncations, infos = result
    assert all(isinstance(r, float) for r in rewards.values())
    assert all(isinstance(t, bool) for t in list(terminations.values()) + list(truncations.values()))
    for info in infos.values():
        assert set(info) >= {"mean_field_reward", "conflicts"}


def test_seeding_gives_identical_episodes():
    actions = np.random.default_rng(0).uniform(-1, 1, size=(40, 6, 3)).astype(np.float32)

    def scripted():
        steps = iter(range(10_000))
        return lambda env: {a: actions[next(steps) % 40][i] for i, a in enumerate(env.possible_agents)
                            if a in env.agents}

    first = play(ffr.ParallelEnv(task="r2t", modules=6, overrides={"episode.t_max": 40}), 7, scripted())
    second = play(ffr.ParallelEnv(task="r2t", modules=6, overrides={"episode.t_max": 40}), 7, scripted())
    other = play(ffr.ParallelEnv(task="r2t", modules=6, overrides={"episode.t_max": 40}), 8, scripted())
    assert len(first) == len(second)
    for x, y in zip(first, second):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(first[0], other[0]), "another seed, another start"


def test_an_episode_truncates_at_t_max_and_removes_every_agent():
    env = ffr.ParallelEnv(task="r2t", modules=6, overrides={"episode.t_max": 5}, seed=2)
    env.reset(seed=2)
    for step in range(5):
        assert env.agents, f"agents gone before T_max, at step {step}"
        _, _, terminations, truncations, infos = env.step(still(env))
    assert env.agents == []
    assert all(truncations.values()) and not any(terminations.values())
    metrics = next(iter(infos.values()))["metrics"]
    assert metrics["steps"] == 5 and 0 <= metrics["congruence"] <= 100
    with pytest.raises(ValueError, match="reset"):
        env.step({})


def test_terminated_modules_leave_the_agents():
    # Each step, exactly the agents that terminated or truncated leave `agents`.
    env = ffr.ParallelEnv(task="r2a", modules=6, overrides={"episode.t_max": 60}, seed=4)
    env.reset(seed=4)
    while env.agents:
        before = list(env.agents)
        _, _, terminations, truncations, _ = env.step(still(env))
        assert set(terminations) == set(before)
        for a in before:
            assert (a in env.agents) == (not terminations[a] and not truncations[a])


def test_bad_actions_raise_and_leave_the_episode_as_it_was():
    env = ffr.ParallelEnv(task="r2t", modules=6, seed=1)
    observations, _ = env.reset(seed=5)
    bad = still(env)
    bad["module_0"] = np.array([0.0, np.nan, 0.0], dtype=np.float32)
    with pytest.raises(ValueError, match="finite"):
        env.step(bad)
    wrong = still(env)
    wrong["module_1"] = np.zeros(2, dtype=np.float32)
    with pytest.raises(ValueError, match="shape"):
        env.step(wrong)
    with pytest.raises(ValueError, match="unknown agents"):
        env.step({**still(env), "module_9": np.zeros(3)})
    partial = still(env)
    del partial["module_2"]
    with pytest.raises(ValueError, match="no action"):
        env.step(partial)
    assert env.agents == env.possible_agents
    np.testing.assert_array_equal(env.state()[0], observations["module_0"])


def test_bad_settings_raise_with_the_clis_message():
    with pytest.raises(ValueError, match="world.v_max"):
        ffr.ParallelEnv(task="r2t", modules=6, overrides={"world.v_max": -1})
    with pytest.raises(ValueError, match="nope"):
        ffr.ParallelEnv(task="nope", modules=6)
    with pytest.raises(FileNotFoundError, match="missing.json"):
        ffr.ParallelEnv(task="r2t", modules=6, config="missing.json")


def test_render_draws_the_current_step_as_rgb():
    env = ffr.ParallelEnv(task="r2t", modules=6, seed=1)
    env.reset(seed=3)
    first = env.render()
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 10, "modules and slots on a background"
    for _ in range(3):
        env.step(still(env))
    later = env.render()
    assert later.shape == first.shape, "the frame keeps its size while modules stay within the task's extent"
    assert not np.array_equal(later, first), "the step under the scene"
    for _ in range(10):
        env.step({a: np.array([1.0, 0.0, 0.0], dtype=np.float32) for a in env.agents})
    moved = env.render()
    assert moved.shape[1] > first.shape[1], "modules pushed beyond the extent widen the view"
    large = env.render(pixels_per_unit=80)
    assert abs(large.shape[1] - 2 * moved.shape[1]) <= 2 and large.shape[0] > moved.shape[0]
    with pytest.raises(ValueError, match="pixels_per_unit"):
        env.render(pixels_per_unit=0)
