"""ParallelEnv as PettingZoo's own conformance tests drive it.

PettingZoo and Gymnasium are not packaged for Debian 12, so the suite cannot import
their tests. Each test below walks through what one upstream function calls and
asserts, in the same order, and names it:

- ``pettingzoo.test.parallel_api_test`` (pettingzoo/test/parallel_test.py);
- ``pettingzoo.test.parallel_seed_test`` (pettingzoo/test/seed_test.py,
  ``check_environment_deterministic_parallel``);
- ``pettingzoo.test.api_test`` on ``pettingzoo.utils.conversions.parallel_to_aec``
  (pettingzoo/test/api_test.py: ``test_observation``,
  ``test_observation_action_spaces`` and ``play_test``), with the AEC turn order that
  the conversion gives: the live agents act one at a time, and the parallel step runs once
  the last of them has acted.

Where PettingZoo is installed, the class is checked to be a ``pettingzoo.ParallelEnv``.
"""

import re

import numpy as np
import pytest

import ffr

MODULES = 6


def make_env(**kwargs):
    return ffr.ParallelEnv(task="r2t", modules=MODULES, **kwargs)


def equal(a, b):
    """Like pettingzoo.utils.env_data_equivalence's data_equivalence for what ffr returns."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(equal(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and np.array_equal(a, b, equal_nan=True)
    if isinstance(a, float) and np.isnan(a):
        return isinstance(b, float) and np.isnan(b)
    return type(a) is type(b) and a == b


def test_the_attributes_pettingzoo_reads():
    env = make_env()
    assert env.unwrapped is env
    assert str(env) == env.metadata["name"] == "ffr_v0"
    assert env.metadata["render_modes"] == ["rgb_array"] and env.metadata["is_parallelizable"]
    assert env.possible_agents == [f"module_{i}" for i in range(MODULES)]
    assert env.max_num_agents == MODULES and env.num_agents == 0
    env.reset(seed=1)
    assert env.num_agents == MODULES
    state = env.state()
    assert state.shape == env.state_space.shape == (MODULES, env.observation_space("module_0").shape[0])
    assert env.state_space.contains(state)
    try:
        import pettingzoo
    except ImportError:
        return
    assert isinstance(env, pettingzoo.ParallelEnv)


def test_observation_bounds_are_finite_where_the_observation_is_bounded():
    env = make_env()
    space = env.observation_space("module_0")
    k = (space.shape[0] - 13) // 8
    unbounded = [0, 1, 2, 3, 6, 7] + [13 + 8 * s + j for s in range(k) for j in (2, 3)]
    assert sorted(np.flatnonzero(~np.isfinite(space.low))) == unbounded
    assert sorted(np.flatnonzero(~np.isfinite(space.high))) == unbounded
    d = 3.0  # observation.sensing_radius
    assert space.low[8] == -d and space.high[9] == d  # target parent, within d
    assert space.low[13] == -d and space.high[14] == d  # first neighbour's position
    for flag in [5, 10, 11, 12] + [13 + 8 * s + j for s in range(k) for j in (4, 5, 6, 7)]:
        assert (space.low[flag], space.high[flag]) == (0.0, 1.0), flag
    assert space.low[4] == pytest.approx(-np.pi / 2) and space.high[4] == pytest.approx(np.pi / 2)


def test_mirrors_parallel_api_test():
    env = make_env(seed=5)
    assert env.unwrapped is env  # not a conversion wrapper
    env.reset(seed=0, options={"options": 1})  # reset takes seed and options
    for _ in range(2):  # MAX_RESETS
        obs, infos = env.reset()
        assert isinstance(obs, dict) and isinstance(infos, dict)
        assert set(env.agents) <= set(obs) and set(env.agents) <= set(infos)
        terminated = dict.fromkeys(env.agents, False)
        truncated = dict.fromkeys(env.agents, False)
        live, finished = set(env.agents), set()
        for _ in range(400):
            actions = {
                a: env.action_space(a).sample()
                for a in env.agents
                if (a in terminated and not terminated[a]) or (a in truncated and not truncated[a])
            }
            obs, rew, terminated, truncated, info = env.step(actions)
            for a in env.agents:
                assert a not in finished, "agent cannot be revived once dead"
                live.add(a)
            for returned in (obs, rew, terminated, truncated, info):
                assert isinstance(returned, dict)
                assert set(returned) == live, "a live agent missed a value, or a dead one got one"
            assert set(env.agents) <= set(env.possible_agents)
            finished |= {a for a in live if terminated[a] or truncated[a]}
            if not env.agents:
                assert finished == set(env.possible_agents)
            for a in env.agents:
                assert env.observation_space(a) is env.observation_space(a)
                assert env.action_space(a) is env.action_space(a)
            live -= {a for a in live if terminated[a] or truncated[a]}
            assert set(env.agents) == live
            if not live:
                break
        assert not live, "a random-action episode of r2t ends within T_max"


def seed_spaces(env):
    """pettingzoo/test/seed_test.py's seed_action_spaces and seed_observation_spaces."""
    for i, a in enumerate(env.possible_agents):
        env.action_space(a).seed(42 + i)
        env.observation_space(a).seed(42 + i)


def test_mirrors_parallel_seed_test():
    env1, env2 = make_env(), make_env()
    for env in (env1, env2):
        env.reset(seed=42)
        seed_spaces(env)
        env.reset(seed=42)
        seed_spaces(env)
    steps = 0
    while env1.agents:
        actions1 = {a: env1.action_space(a).sample() for a in env1.agents}
        actions2 = {a: env2.action_space(a).sample() for a in env2.agents}
        assert equal(actions1, actions2), "Incorrect action seeding"
        out1, out2 = env1.step(actions1), env2.step(actions2)
        for part, (a, b) in zip(("observations", "rewards", "terminations", "truncations", "infos"), zip(out1, out2)):
            assert equal(a, b), f"Incorrect {part}"
        steps += 1
        if steps >= 500 * MODULES or any(out1[2].values()) or any(out1[3].values()):
            break
    assert steps > 0


def check_observation(observation, space):
    """api_test.py's test_observation (what it warns about, asserted) and play_test's bound."""
    assert isinstance(observation, np.ndarray) and np.issubdtype(observation.dtype, np.number)
    assert not np.isinf(observation).any() and not np.isnan(observation).any()
    assert observation.ndim == 1 and observation.shape == space.shape and observation.dtype == space.dtype
    assert not np.all(observation == 0)
    assert space.contains(observation), f"Out of bounds observation: {observation}"


def test_mirrors_api_test_on_parallel_to_aec():
    # sensor noise makes the bounds of the sensed vectors part of what is tested
    env = make_env(seed=9, overrides={"faults.sensor_noise": 0.05})
    env.reset(seed=0, options={"options": 1})
    observations, _ = env.reset()
    agent_0 = env.agents[0]
    check_observation(observations[agent_0], env.observation_space(agent_0))
    # test_observation_action_spaces
    for a in env.agents:
        obs_space, act_space = env.observation_space(a), env.action_space(a)
        assert isinstance(obs_space, ffr.Box) and isinstance(act_space, ffr.Box)
        assert re.match("[a-z]+_[0-9]+", a)
        assert obs_space.shape == env.observation_space(agent_0).shape
        assert np.all(np.isfinite(act_space.low)) and np.all(np.isfinite(act_space.high))
        assert np.all(act_space.low < act_space.high) and act_space.low.shape == act_space.shape
        assert np.all(obs_space.low <= obs_space.high)
    # play_test, in the conversion's turn order
    finished, pending, turns = set(), {}, 0
    while env.agents and turns < 1000 * MODULES:
        for a in list(env.agents):
            assert a not in finished, "agents cannot resurrect"
            check_observation(observations[a], env.observation_space(a))
            pending[a] = env.action_space(a).sample()
            turns += 1
        observations, rewards, terminations, truncations, infos = env.step(pending)
        pending = {}
        assert env.num_agents == len(env.agents)
        for a in rewards:
            float(rewards[a])
            assert isinstance(terminations[a], bool) and isinstance(truncations[a], bool)
            assert isinstance(infos[a], dict)
            if terminations[a] or truncations[a]:
                finished.add(a)
        assert set(env.agents) <= set(env.possible_agents)
    assert not env.agents and finished == set(env.possible_agents), "not all agents finished"


@pytest.mark.parametrize("seed", [10**30, 2**64, -1, 1.5, "7", True])
def test_a_seed_that_is_not_a_64_bit_integer_raises(seed):
    with pytest.raises(ValueError, match="seed must be an integer in"):
        make_env().reset(seed=seed)
    with pytest.raises(ValueError, match="seed must be an integer in"):
        make_env(seed=seed)
    with pytest.raises(ValueError, match="seed must be an integer in"):
        ffr.BatchEnv(task="r2t", worlds=1, modules=MODULES, threads=1, seed=seed)


def test_the_largest_64_bit_seed_is_accepted_and_reproducible():
    a, b = make_env(), make_env()
    obs_a, _ = a.reset(seed=2**64 - 1)
    obs_b, _ = b.reset(seed=np.uint64(2**64 - 1))
    assert equal(obs_a, obs_b)
