"""`WorldVectorEnv`: N copies of `WorldEnv` behind Gymnasium's `VectorEnv` interface, with the reward
vector kept: rewards of shape (N, 3) and a `reward_space` to match.

Gymnasium's own `SyncVectorEnv` and `AsyncVectorEnv` hold one float of reward per environment, so
they cannot carry a reward vector; `gymnasium.make_vec("pmrobot/World-v0", num_envs=N)` therefore
returns this class (the registered `vector_entry_point`). Their `sync` and `async` modes work through
`pmrobot.wrappers.ScalarReward` (`wrappers=[ScalarReward]`, the explicit choice of a weighting); without
it their first step fails, as numpy cannot store a vector in one float.

The interface is arrays in, arrays out: nothing outside this class sees the sub-environments. Today
its inside is a loop over `WorldEnv`; an engine batched over robots can replace `_step_all` and
`_reset_all` without changing what callers see.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from pmrobot.env.settings import EnvConfig
from pmrobot.env.world_env import WorldEnv
from pmrobot.world.worldfile import World, load_world


class WorldVectorEnv(VectorEnv):
    """`num_envs` robots in one world; `step` takes actions (N, 2) and returns observations (N, d),
    rewards (N, 3) float32 in OBJECTIVES order, terminations and truncations (N,) and Gymnasium's
    vector infos. Episodes reset automatically on the step after they end (`AutoresetMode.NEXT_STEP`,
    as Gymnasium's own vector environments): that step returns the reset observation, zero rewards."""

    metadata = {**WorldEnv.metadata, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self, num_envs: int = 1, world: str | Path | World = "paper", config: EnvConfig | None = None,
        render_mode: str | None = None, **overrides,
    ):
        if int(num_envs) < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        world = world if isinstance(world, World) else load_world(world)
        self.num_envs = int(num_envs)
        self.envs = [WorldEnv(world, config, render_mode=render_mode if i == 0 else None, **overrides) for i in range(self.num_envs)]
        first = self.envs[0]
        self.render_mode = render_mode
        self.metadata = {**first.metadata, "autoreset_mode": AutoresetMode.NEXT_STEP}
        self.reward_dim = first.reward_dim
        self.single_observation_space = first.observation_space
        self.single_action_space = first.action_space
        self.single_reward_space = first.reward_space
        self.observation_space = batch_space(first.observation_space, self.num_envs)
        self.action_space = batch_space(first.action_space, self.num_envs)
        self.reward_space = spaces.Box(-np.inf, np.inf, shape=(self.num_envs, self.reward_dim), dtype=np.float32)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)

    # -- the inside: a loop today ---------------------------------------------------------------

    def _reset_all(self, seeds: list[int | None], options: dict | None):
        results = [env.reset(seed=s, options=options) for env, s in zip(self.envs, seeds)]
        return np.stack([obs for obs, _ in results]), [info for _, info in results]

    def _step_all(self, actions: np.ndarray):
        obs = np.zeros((self.num_envs, *self.single_observation_space.shape), dtype=self.single_observation_space.dtype)
        rewards = np.zeros((self.num_envs, self.reward_dim), dtype=np.float32)
        terminated = np.zeros(self.num_envs, dtype=bool)
        truncated = np.zeros(self.num_envs, dtype=bool)
        infos = []
        for i, env in enumerate(self.envs):
            if self._autoreset[i]:
                obs[i], info = env.reset()
            else:
                obs[i], rewards[i], terminated[i], truncated[i], info = env.step(actions[i])
            infos.append(info)
        return obs, rewards, terminated, truncated, infos

    # -- the VectorEnv API ----------------------------------------------------------------------

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        """`seed`: an int seeds environment i with seed + i (deterministic across the vector), or
        one seed per environment."""
        if seed is None or isinstance(seed, int | np.integer):
            seeds = [None if seed is None else int(seed) + i for i in range(self.num_envs)]
            super().reset(seed=None if seed is None else int(seed))
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"give one seed per environment ({self.num_envs}), got {len(seeds)}")
            super().reset(seed=seeds[0])
        obs, infos = self._reset_all(seeds, options)
        self._autoreset[:] = False
        return obs, self._batch_infos(infos)

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float32).reshape(self.num_envs, -1)
        obs, rewards, terminated, truncated, infos = self._step_all(actions)
        self._autoreset = terminated | truncated
        return obs, rewards, terminated, truncated, self._batch_infos(infos)

    def _batch_infos(self, infos: list[dict]) -> dict:
        out: dict = {}
        for i, info in enumerate(infos):
            out = self._add_info(out, info, i)
        return out

    def render(self):
        """The first environment's frame (rgb_array), or its window (human)."""
        return self.envs[0].render()

    def close_extras(self, **kwargs):
        for env in self.envs:
            env.close()
