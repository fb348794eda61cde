"""`WorldSetEnv`: several worlds behind one environment, a world per episode (training across maps).

`reset(options={"world": i, ...})` runs world i of the set (the other options are that world's, as
`WorldEnv` takes them: a task's start and target); without "world" a world is drawn from the
environment's `np_random`. Each world has its own `WorldEnv`, built at its first episode, whose
cost-to-go fields come from its own file; everything else an episode reads (`world`, `config`,
`time_limit_s`, `task_set`, ...) is the running world's.

One learner drives every world, so its inputs must mean the same on each: the set is refused unless
every world gives the same input layout and normalisation (`env.input_distance_m` > 0, and
`env.position_inputs: false`, make them independent of a world's bounds). The fields of all worlds
must fit in the fields' cache together (`check_set_field_memory`), so that no episode waits for a
solve done before; both are checked before anything is solved.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from pmrobot.env.settings import EnvConfig, check_set_field_memory, observation_layout
from pmrobot.env.world_env import WorldEnv
from pmrobot.files.yamlread import FileProblems, Problem
from pmrobot.world.worldfile import World


class InputsDiffer(FileProblems):
    """Worlds of one set whose learner inputs would be scaled differently."""


def check_same_inputs(cfg: EnvConfig, worlds: list[World]) -> None:
    """InputsDiffer unless every world gives the first's observation layout and input normalisation."""
    _, _, offset, scale = observation_layout(cfg, worlds[0])
    for world in worlds[1:]:
        _, _, o, s = observation_layout(cfg, world)
        if o.shape != offset.shape or not (np.array_equal(o, offset) and np.array_equal(s, scale)):
            why = ("the x, y inputs are scaled to each world's bounds: set env.position_inputs: false"
                   if cfg.position_inputs else "distances are scaled by each world's diagonal: set env.input_distance_m (for example 10)")
            raise InputsDiffer([Problem(world.source, 1, 1, "env", (
                f"this world's learner inputs are normalised differently from '{worlds[0].name}' ({worlds[0].source}), so one "
                f"learner cannot drive both: {why}, so that the inputs mean the same on every map"
            ))])


class WorldSetEnv(gym.Env):
    """The worlds of `worlds` behind one Gymnasium environment (see the module's text)."""

    metadata = WorldEnv.metadata
    reward_dim = WorldEnv.reward_dim

    def __init__(self, worlds: list[World], config: EnvConfig | None = None):
        if not worlds:
            raise ValueError("a world set needs at least one world")
        config = config or EnvConfig()
        self.check(config, worlds)
        self.worlds = list(worlds)
        self._config = config
        self._envs: dict[int, WorldEnv] = {}
        self._driving: str | None = None
        self._fresh_physics = False
        self.index = 0
        """the running world's place in the set"""
        self._env = self.world_env(0)
        layouts = [observation_layout(config, w) for w in self.worlds]
        low = np.min([layout[0] for layout in layouts], axis=0)
        high = np.max([layout[1] for layout in layouts], axis=0)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = self._env.action_space
        self.reward_space = self._env.reward_space
        self.input_offset, self.input_scale = self._env.input_offset, self._env.input_scale

    @staticmethod
    def check(config: EnvConfig, worlds: list[World]) -> None:
        """What a set must pass before anything is solved: the same inputs on every world
        (InputsDiffer), and every world's fields within the fields' memory (FieldsTooLarge)."""
        check_same_inputs(config, worlds)
        check_set_field_memory(config, worlds)

    def world_env(self, index: int) -> WorldEnv:
        """World `index`'s own environment (built, and its fields solved, at its first use)."""
        env = self._envs.get(index)
        if env is None:
            env = self._envs[index] = WorldEnv(self.worlds[index], self._config)
            env.fresh_physics, env.driving = self._fresh_physics, self._driving
        return env

    @property
    def driving(self) -> str | None:
        return self._driving

    @driving.setter
    def driving(self, value: str | None) -> None:
        self._driving = value
        self._env.driving = value

    @property
    def fresh_physics(self) -> bool:
        return self._fresh_physics

    @fresh_physics.setter
    def fresh_physics(self, value: bool) -> None:
        self._fresh_physics = value
        for env in self._envs.values():
            env.fresh_physics = value

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        options = dict(options or {})
        if "world" in options:
            index = options.pop("world")
            if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= index < len(self.worlds):
                raise ValueError(f"reset option 'world': expected a world's place in the set, 0 to {len(self.worlds) - 1}, got {index!r}")
        else:
            index = int(self.np_random.integers(len(self.worlds)))
        self.index = int(index)
        self._env = self.world_env(self.index)
        self._env.driving = self._driving
        obs, info = self._env.reset(seed=seed, options=options)
        info["world"] = self.index
        return obs, info

    def step(self, action):
        return self._env.step(action)

    def render(self):
        return self._env.render()

    def close(self):
        for env in self._envs.values():
            env.close()

    def __getattr__(self, name: str):
        if name.startswith("_"):  # also while unpickling, before _env exists
            raise AttributeError(name)
        return getattr(self._env, name)

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_envs"], state["_env"] = {}, None  # a robot's process builds its own worlds' environments
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._env = self.world_env(self.index)
