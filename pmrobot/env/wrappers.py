"""Wrappers that open `WorldEnv` to other libraries' agents.

- `DiscreteTorques`: the Q-net's torque box as `Discrete(n x n)` over the very grid the vector
  Q-net searches (`torque_grid`), so value-based agents (DQN and kin) run on any world.
- `ScalarReward`: the weighted sum `w . r` of the reward vector, for single-objective libraries
  (MO-Gymnasium's `LinearReward` does the same; this one needs no MO-Gymnasium). The vector stays
  in `info["vector_reward"]`.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.physics.torques import torque_grid


class DiscreteTorques(gym.ActionWrapper):
    """Action `i` of `Discrete(size**2)` is the torque pair `torque_grid(bound, size)[i]`."""

    def __init__(self, env: gym.Env, size: int = 5):
        super().__init__(env)
        if size < 2:
            raise ValueError("size must be at least 2")
        box = env.action_space
        self.grid = torque_grid(float(box.high[0]), size).astype(box.dtype)
        self.action_space = spaces.Discrete(len(self.grid))

    def action(self, action) -> np.ndarray:
        return self.grid[int(action)]


class ScalarReward(gym.Wrapper):
    """Reward `weights . r` (float) in place of the vector r; `weights` in OBJECTIVES order
    (energy, hasty, safe), default all ones."""

    def __init__(self, env: gym.Env, weights=None):
        super().__init__(env)
        dim = env.unwrapped.reward_dim
        self.weights = np.ones(dim, dtype=np.float32) if weights is None else np.asarray(weights, dtype=np.float32)
        if self.weights.shape != (dim,):
            raise ValueError(f"weights must have {dim} entries, one per objective {OBJECTIVES[:dim]}")

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        info = {**info, "vector_reward": reward}
        return obs, float(np.dot(self.weights, reward)), terminated, truncated, info
