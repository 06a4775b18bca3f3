"""ffr for Python: the freeform-module simulator as a multi-agent environment.

``ParallelEnv`` follows PettingZoo's Parallel API (one dict entry per module);
``BatchEnv`` steps many worlds at once on numpy arrays that view ffr's own buffers;
``load_policy`` acts with a policy that ``ffr train`` wrote.
Bad input raises ``ValueError`` (or ``FileNotFoundError``) with the CLI's message.
"""

import numpy as np

from . import _core

__all__ = ["ParallelEnv", "BatchEnv", "Box", "Policy", "load_policy", "shapes", "read_episode"]

ACTION_SIZE = _core.action_size

try:  # real spaces when gymnasium is there; PettingZoo and gymnasium are not in Debian 12
    from gymnasium.spaces import Box
except ImportError:

    class Box:
        """The subset of gymnasium.spaces.Box that ffr's spaces need."""

        def __init__(self, low, high, shape, dtype=np.float32, seed=None):
            self.shape = tuple(shape)
            self.dtype = np.dtype(dtype)
            self.low = np.array(np.broadcast_to(low, self.shape), dtype=self.dtype)
            self.high = np.array(np.broadcast_to(high, self.shape), dtype=self.dtype)
            self._rng = np.random.default_rng(seed)

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)
            return [seed]

        def sample(self):
            low = np.where(np.isfinite(self.low), self.low, -1.0)
            high = np.where(np.isfinite(self.high), self.high, 1.0)
            return self._rng.uniform(low, high).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


try:  # ParallelEnv is a pettingzoo.ParallelEnv where PettingZoo is installed
    from pettingzoo import ParallelEnv as _ParallelBase
except ImportError:
    _ParallelBase = object


def _checked_seed(seed):
    """``seed`` as an int in [0, 2**64), the seeds ffr's runs take; ValueError otherwise."""
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed must be an integer in [0, 2**64), got {seed!r}")
    if not 0 <= int(seed) < 2**64:
        raise ValueError(f"seed must be an integer in [0, 2**64), got {seed}: it does not fit in 64 bits")
    return int(seed)


def _overrides(overrides):
    """{"world.v_max": 1.0} as the CLI's --set arguments."""
    import json

    return [f"{key}={value if isinstance(value, str) else json.dumps(value)}" for key, value in overrides.items()]


class ParallelEnv(_ParallelBase):
    """One self-reconfiguration task, each module an agent ("module_0", ...).

    A module leaves ``agents`` once it terminates (the distributed protocol stops it) and
    every module leaves when the episode ends. ``infos[agent]`` holds its mean-field
    reward and the conflicts it caused in the step; when the episode ends, also the
    episode's metrics (MC, AT, CR, ...).

    It subclasses ``pettingzoo.ParallelEnv`` when PettingZoo is installed, and has the same
    attributes without it (``unwrapped``, ``metadata``, ``possible_agents``,
    ``max_num_agents``, ``num_agents``, ``state()``, ``state_space``), so PettingZoo's
    wrappers and tests take it. The observation space is finite where the observation is
    bounded (flags, the coordination input, vectors within the sensing radius) and
    infinite elsewhere (goal vector, velocities, parent vector); docs/python.md.
    """

    metadata = {"name": "ffr_v0", "is_parallelizable": True, "render_modes": ["rgb_array"]}

    def __init__(self, task="r2t", modules=12, config=None, overrides=None, seed=None, render_mode="rgb_array"):
        if render_mode != "rgb_array":
            raise ValueError(f"render_mode must be 'rgb_array' (the one ffr draws), got {render_mode!r}")
        self.render_mode = render_mode
        self._env = _core.Env(task, modules, config or "", _overrides(overrides or {}))
        self.possible_agents = [f"module_{i}" for i in range(self._env.modules)]
        self.agents = []
        self._index = {name: i for i, name in enumerate(self.possible_agents)}
        self._seeds = np.random.default_rng(None if seed is None else _checked_seed(seed))
        size = self._env.observation_size
        low, high = self._env.observation_bounds()
        self._observation_space = Box(low, high, (size,), np.float32)
        self._action_space = Box(-1.0, 1.0, (ACTION_SIZE,), np.float32)
        self.state_space = Box(np.tile(low, (self._env.modules, 1)), np.tile(high, (self._env.modules, 1)),
                               (self._env.modules, size), np.float32)
        self._actions = np.zeros((self._env.modules, ACTION_SIZE), dtype=np.float32)

    @property
    def unwrapped(self):
        return self

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def observation_space(self, agent):
        self._check_name(agent)
        return self._observation_space

    def action_space(self, agent):
        self._check_name(agent)
        return self._action_space

    def reset(self, seed=None, options=None):
        if seed is not None:
            self._seeds = np.random.default_rng(_checked_seed(seed))
        self._env.reset(int(self._seeds.integers(0, 2**63)))
        self.agents = list(self.possible_agents)
        observations = self._env.observations()
        return ({a: observations[i].copy() for i, a in enumerate(self.agents)}, {a: {} for a in self.agents})

    def step(self, actions):
        if not self.agents:
            raise ValueError("step() after the episode ended: call reset() first")
        unknown = [a for a in actions if a not in self._index]
        if unknown:
            raise ValueError(f"unknown agents {unknown}: the agents are module_0 .. module_{len(self.possible_agents) - 1}")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for active agents {missing}")
        inactive = [a for a in actions if a not in self.agents]
        if inactive:
            raise ValueError(f"agents {inactive} are not active (terminated); give actions for env.agents only")
        self._actions[:] = 0.0  # terminated modules hold still, as the protocol makes them
        for agent, action in actions.items():
            action = np.asarray(action, dtype=np.float32)
            if action.shape != (ACTION_SIZE,):
                raise ValueError(f"the action of {agent} must have shape ({ACTION_SIZE},), got {action.shape}")
            self._actions[self._index[agent]] = action
        self._env.step(self._actions)
        acting = self.agents
        observations, rewards = self._env.observations(), self._env.rewards()
        mean_field, conflicts = self._env.mean_field_rewards(), self._env.step_conflicts()
        stopped = self._env.terminated_modules()
        done, truncated = self._env.done, self._env.truncated
        obs, rew, term, trunc, infos = {}, {}, {}, {}, {}
        for agent in acting:
            i = self._index[agent]
            obs[agent] = observations[i].copy()
            rew[agent] = float(rewards[i])
            term[agent] = bool(stopped[i] or (done and not truncated))
            trunc[agent] = bool(truncated and not stopped[i])
            infos[agent] = {"mean_field_reward": float(mean_field[i]), "conflicts": int(conflicts[i])}
        if done:
            metrics = self._env.metrics()
            for agent in acting:
                infos[agent]["metrics"] = metrics
        self.agents = [a for a in acting if not (term[a] or trunc[a])]
        return obs, rew, term, trunc, infos

    def state(self):
        """All observations, modules in order, shape (modules, observation size), within
        ``state_space`` (for centralised critics)."""
        return self._env.observations().copy()

    def render(self, pixels_per_unit=40, labels=True):
        """The current step as an RGB array (height, width, 3) of uint8: modules, latches,
        target slots, rings on the modules that caused a conflict, and the step. The size is
        the same for every step while the modules stay within the start's and target's extent."""
        return self._env.render(int(pixels_per_unit), bool(labels))

    def close(self):
        self.agents = []

    def __str__(self):
        return self.metadata["name"]

    def _check_name(self, agent):
        if agent not in self._index:
            raise ValueError(f"unknown agent {agent!r}")


class BatchEnv:
    """``worlds`` worlds of ``modules`` modules, stepped together on ``threads`` threads.

    ``observations`` (worlds, modules, obs), ``rewards`` and ``mean_field_rewards``
    (worlds, modules), ``dones`` and ``truncations`` (worlds,), and ``active`` (worlds,
    modules) are read-only numpy views of ffr's buffers: no copy, and they change in place
    at each step. A world whose episode ends is reset at once; ``dones[b]`` says so for that
    step and ``final_metrics(b)`` has its figures. ``active[b, i]`` is 1 when module i acts in
    the next step: 0 once the distributed protocol has stopped it (its actions are then
    ignored). A module's return ends at a step when ``dones[b]`` is set or it is no longer
    active. The GIL is released while the worlds step.
    """

    def __init__(self, task="r2t", worlds=64, modules=12, threads=2, seed=0, config=None, overrides=None):
        self._env = _core.BatchEnv(task, worlds, modules, threads, _checked_seed(seed), config or "",
                                   _overrides(overrides or {}))
        self.worlds, self.modules = self._env.worlds, self._env.modules
        self.observation_size = self._env.observation_size
        self.observations = self._env.observations
        self.rewards = self._env.rewards
        self.mean_field_rewards = self._env.mean_field_rewards
        self.dones = self._env.dones
        self.truncations = self._env.truncations
        self.active = self._env.active

    def reset(self, round=0):
        self._env.reset(round)
        return self.observations

    def step(self, actions):
        """``actions``: (worlds, modules, 3) in [-1, 1]; returns the observation view."""
        self._env.step(actions)
        return self.observations

    def final_metrics(self, world):
        return self._env.final_metrics(world)

    @property
    def episodes_finished(self):
        return self._env.episodes_finished


class Policy:
    """A policy that ``ffr train`` wrote (its run folder or checkpoint.pt), acting as in
    ``ffr eval``: one forward pass for every observation given.

    Each observation's coordination input (APPO's alpha_i, CoPO's psi_i) is the policy's
    own, written in by module index, so observations straight from ``ParallelEnv`` or
    ``BatchEnv`` are right as they are. ``begin_episode(seed, modules)`` draws that input for
    an episode (CoPO draws psi_i per episode) and seeds the sampler; the policy starts as
    after ``begin_episode(0, trained_modules)``.
    """

    def __init__(self, path):
        self._policy = _core.Policy(str(path))
        self.algorithm = self._policy.algorithm
        self.base = self._policy.base
        self.task = self._policy.task
        self.observation_size = self._policy.observation_size
        self.trained_modules = self._policy.trained_modules

    @property
    def modules(self):
        """The module count of the current episode (begin_episode sets it)."""
        return len(self._policy.coordination)

    @property
    def coordination(self):
        """Each module's coordination input in the current episode."""
        return np.asarray(self._policy.coordination, dtype=np.float32)

    def begin_episode(self, seed, modules=None):
        self._policy.begin_episode(_checked_seed(seed), self.trained_modules if modules is None else int(modules))

    def act(self, observations, deterministic=True):
        """Actions in [-1, 1] for ``observations``: an array (..., modules, obs) gives an
        array (..., modules, 3), module i at index i of the second-to-last axis; a dict keyed
        by agent ("module_3") gives a dict. Deterministic acts with the Gaussian mean;
        otherwise it samples. A residual policy (``base == "greedy"``) adds the greedy
        law's action for each observation before the clip, as every ffr controller does."""
        if isinstance(observations, dict):
            if not observations:
                return {}
            agents = list(observations)
            index = np.array([_module_index(a) for a in agents], dtype=np.int32)
            stacked = np.stack([np.asarray(observations[a], dtype=np.float32) for a in agents])
            actions = self._policy.act(stacked, index, bool(deterministic))
            return {a: actions[k] for k, a in enumerate(agents)}
        obs = np.asarray(observations, dtype=np.float32)
        if obs.ndim < 2 or obs.shape[-1] != self.observation_size:
            raise ValueError(f"observations must have shape (..., modules, {self.observation_size}), got {obs.shape}: "
                             f"this policy was trained with observation size {self.observation_size}")
        if obs.shape[-2] != self.modules:
            raise ValueError(f"observations hold {obs.shape[-2]} modules but the episode has {self.modules}: "
                             f"call begin_episode(seed, modules={obs.shape[-2]}) first")
        index = np.broadcast_to(np.arange(obs.shape[-2], dtype=np.int32), obs.shape[:-1]).reshape(-1)
        actions = self._policy.act(obs.reshape(-1, self.observation_size), index, bool(deterministic))
        return actions.reshape(obs.shape[:-1] + (ACTION_SIZE,))


def _module_index(agent):
    prefix = "module_"
    if not (isinstance(agent, str) and agent.startswith(prefix) and agent[len(prefix):].isdigit()):
        raise ValueError(f"unknown agent {agent!r}: agents are named module_0, module_1, ...")
    return int(agent[len(prefix):])


def load_policy(path):
    """The policy in ``path``: a run folder of ``ffr train`` or its checkpoint.pt."""
    return Policy(path)


class _Shapes:
    """Shapes as dicts of numpy arrays: positions (N, 2), parents (N, -1 for the root)."""

    @staticmethod
    def generate(name, modules):
        return _core.generate_shape(name, modules)

    @staticmethod
    def load(path):
        return _core.load_shape(path)


shapes = _Shapes()


def read_episode(path):
    """An episode record (``ffr rollout``'s episodes/*.json) as numpy arrays: positions
    (frames, N, 2), parents and terminated (frames, N), steps, goals, events, metrics, and
    what the viewer's inspector shows: velocities (frames, N, 2), rewards and coordination
    (frames, N), each None in a record written before it was kept, and the controller."""
    return _core.read_episode(path)
