"""Gymnasium's calling convention for revolvec's tasks and rewards.

TaskEnv steps one of revolvec's own tasks (the same C++ simulator training
uses); RewardWrapper replaces any Gymnasium-style environment's reward with
a compiled program's total and puts the components in `info`;
VectorRewardWrapper does the same for a vectorised environment through
Reward.batch. Gymnasium is not a dependency: when it is importable the
classes derive from gymnasium.Env / gymnasium.Wrapper and use its spaces,
and otherwise from the minimal stand-ins below, which have the same methods.
"""
import numpy as np

from . import _core

try:
    import gymnasium as _gymnasium
except ImportError:  # the duck-typed stand-ins below
    _gymnasium = None


class Box:
    """A box of float64 values (gymnasium.spaces.Box's fields and methods)."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.low = np.broadcast_to(np.asarray(low, dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype), shape).copy()
        self.shape, self.dtype = shape, np.dtype(dtype)
        self._rng = np.random.default_rng(seed)

    def sample(self):
        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(low, high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class Discrete:
    """n choices 0..n-1 (gymnasium.spaces.Discrete's fields and methods)."""

    def __init__(self, n, seed=None):
        self.n, self.shape, self.dtype = int(n), (), np.dtype(np.int64)
        self._rng = np.random.default_rng(seed)

    def sample(self):
        return int(self._rng.integers(self.n))

    def contains(self, x):
        return isinstance(x, (int, np.integer)) and 0 <= int(x) < self.n

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def __repr__(self):
        return f"Discrete({self.n})"


class _Env:
    """The stand-in for gymnasium.Env."""
    metadata = {"render_modes": []}
    render_mode = None

    @property
    def unwrapped(self):
        return self

    def close(self):
        pass


class _Wrapper:
    """The stand-in for gymnasium.Wrapper: forwards what it does not define."""

    def __init__(self, env):
        self.env = env

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self.env, name)

    @property
    def unwrapped(self):
        return getattr(self.env, "unwrapped", self.env)

    @property
    def action_space(self):
        return self.env.action_space

    @property
    def observation_space(self):
        return self.env.observation_space

    def reset(self, **kwargs):
        return self.env.reset(**kwargs)

    def close(self):
        return self.env.close()


_EnvBase = _gymnasium.Env if _gymnasium else _Env
_WrapperBase = _gymnasium.Wrapper if _gymnasium else _Wrapper


def _space(description):
    if _gymnasium:
        spaces = _gymnasium.spaces
        if description["kind"] == "discrete":
            return spaces.Discrete(description["n"])
        return spaces.Box(np.array(description["low"]), np.array(description["high"]), dtype=np.float64)
    if description["kind"] == "discrete":
        return Discrete(description["n"])
    return Box(description["low"], description["high"])


def as_reward(program, task=None):
    """A Reward from a Reward, a Program, or a program's text or path."""
    if isinstance(program, _core.Reward):
        return program
    if isinstance(program, _core.Program):
        return program.compile()
    from . import compile as compile_program
    return compile_program(program, task=task)


class TaskEnv(_EnvBase):
    """One of revolvec's tasks: reset(seed) -> (observation, info),
    step(action) -> (observation, reward, terminated, truncated, info).

    info["variables"] holds the reward-visible variables by name (and
    TaskEnv.variables the flat slot array). The reward is the task's own
    (info["env_reward"] too), or a program's total when `reward` is given,
    with its components in info["reward_components"]."""

    def __init__(self, name_or_dir, reward=None, seed=None):
        self._sim = _core._Simulator(str(name_or_dir))
        self.task = self._sim.info
        self.spec_name = self.task["name"]
        self.action_space = _space(self._sim.action_space())
        size = self._sim.observation_size
        self.observation_space = (_gymnasium.spaces.Box(-np.inf, np.inf, (size,), dtype=np.float64) if _gymnasium
                                  else Box(-np.inf, np.inf, (size,)))
        self._discrete = self._sim.action_space()["kind"] == "discrete"
        self._reward = None if reward is None else as_reward(reward, task=str(name_or_dir))
        if self._reward is not None and self._reward.program.env != self.task["name"]:
            raise ValueError(f"the reward is for {self._reward.program.env}, the task is {self.task['name']}")
        self._fields = [(v["name"], v["slot"], v["size"]) for v in self.task["variables"]]
        self._next_seed = 0 if seed is None else int(seed)
        self.variables = None

    def _variables(self):
        return {name: (float(self.variables[slot]) if size == 1 else self.variables[slot:slot + size].copy())
                for name, slot, size in self._fields}

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._next_seed = int(seed)
        observation, self.variables = self._sim.reset(self._next_seed)
        self._next_seed += 1
        return observation, {"variables": self._variables()}

    def step(self, action):
        action = np.atleast_1d(np.asarray(action, dtype=np.float64))
        observation, self.variables, env_reward, terminated, truncated = self._sim.step(action)
        info = {"variables": self._variables(), "env_reward": env_reward}
        reward = env_reward
        if self._reward is not None:
            reward, info["reward_components"] = self._reward(self.variables)
        return observation, reward, terminated, truncated, info

    def expert_reward(self):
        """The paper's expert reward on the current variables."""
        return self._sim.expert_reward()


class RewardWrapper(_WrapperBase):
    """Replaces an environment's reward with a compiled program's total.

    `variables(env, observation, action, info)` returns the program's
    variables (a dict of names, or a flat array of the schema's slots);
    without it, info["variables"] is used (as TaskEnv provides). The
    components go to info["reward_components"], the replaced reward to
    info["env_reward"]."""

    def __init__(self, env, program, variables=None, task=None):
        super().__init__(env)
        self.reward = as_reward(program, task=task)
        self._variables = variables

    def step(self, action):
        observation, env_reward, terminated, truncated, info = self.env.step(action)
        variables = (self._variables(self.env, observation, action, info) if self._variables
                     else info["variables"])
        total, components = self.reward(variables)
        info = dict(info)
        info["reward_components"], info["env_reward"] = components, env_reward
        return observation, total, terminated, truncated, info


class VectorRewardWrapper(_WrapperBase):
    """RewardWrapper for a vectorised environment (N sub-environments per
    step): `variables(env, observations, actions, infos)` returns a dict of
    (N, ...) arrays or an (N, slots) array; the rewards come from one
    Reward.batch call, the components as arrays in infos["reward_components"]."""

    def __init__(self, env, program, variables, task=None):
        super().__init__(env)
        self.reward = as_reward(program, task=task)
        self._variables = variables

    def step(self, actions):
        observations, env_rewards, terminated, truncated, infos = self.env.step(actions)
        totals, components = self.reward.batch(self._variables(self.env, observations, actions, infos))
        infos = dict(infos)
        infos["reward_components"], infos["env_reward"] = components, env_rewards
        return observations, totals, terminated, truncated, infos
