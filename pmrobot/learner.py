"""Multi-dimensional Q-learning with cross-criticism (paper §3.4, Steps 1-8).

At every step every component k of the vector Q-net is moved towards its own target
`r_k(t+1) + gamma * max_a Q_k(s', a)` (no bootstrap from a terminal state): each component is an
off-policy Q-learner of its own objective, whatever behaviour drives the robot. The executing
behaviour p picks the next control as its own argmax over the action grid, plus Gaussian noise of
`sigma = sigma_max / (1 + e^(r_p(t+1)))` (Step 8), clipped to the box. With cross-criticism off,
only component p learns (the ablation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

from .qnet import VectorQNet


@dataclass(frozen=True)
class LearnerConfig:
    gamma: float = 0.7
    """discount per control step"""
    gamma_energy: float = 0.0
    """the energy component's own discount; 0: gamma"""
    gamma_hasty: float = 0.0
    """the hasty component's own discount; 0: gamma"""
    gamma_safe: float = 0.0
    """the safe component's own discount; 0: gamma"""

    def gammas(self) -> tuple[float, float, float]:
        """Discount per objective, in OBJECTIVES order."""
        return tuple(g or self.gamma for g in (self.gamma_energy, self.gamma_hasty, self.gamma_safe))
    lr: float = 0.001
    """SGD step size on 0.5 * TD error^2"""
    grid_size: int = 5
    """the max over U_q searches a grid_size x grid_size grid of (u_qr, u_ql)"""
    hidden: int = 50
    """hidden sigmoid units per objective (paper: 50)"""
    init_scale: float = 0.5
    """initial weights uniform in [-init_scale, init_scale]"""
    sigma_max_factor: float = 2.0
    """sigma_max = sigma_max_factor x the torque bound (the paper's sigma is unitless)"""
    cross_criticism: bool = True
    """every component learns at every step; false: component k learns only in behaviour k's trials"""


class Learner:
    """The vector Q-net, its action grid, and the update and exploration rules."""

    def __init__(self, cfg: LearnerConfig, bound: float, input_offset: np.ndarray, input_scale: np.ndarray, objectives: int, seed: int):
        self.cfg = cfg
        self.bound = bound
        self.objectives = objectives
        self.net = VectorQNet(objectives, cfg.hidden, cfg.init_scale, seed)
        self.rng = np.random.default_rng(seed)
        self._offset = torch.as_tensor(input_offset, dtype=torch.float32)
        self._scale = torch.as_tensor(input_scale, dtype=torch.float32)
        levels = np.linspace(-bound, bound, cfg.grid_size)
        u_r, u_l = np.meshgrid(levels, levels, indexing="ij")
        self.grid = np.stack([u_r.ravel(), u_l.ravel()], axis=1)  # (candidates, 2) as [u_qr, u_ql]
        self._grid_inputs = self.action_inputs(self.grid)  # (candidates, 2)
        self.sigma_max = cfg.sigma_max_factor * bound
        self._gammas = torch.tensor(cfg.gammas()[:objectives], dtype=torch.float32)
        # Which components learn in behaviour p's trials: all of them, or only p (the ablation).
        self._masks = torch.ones(objectives, objectives) if cfg.cross_criticism else torch.eye(objectives)

    def state_inputs(self, observation: np.ndarray) -> torch.Tensor:
        """Q-net inputs 1-14: the observation normalised to O(1)."""
        return (torch.as_tensor(observation, dtype=torch.float32) - self._offset) / self._scale

    def action_inputs(self, u_q: np.ndarray) -> torch.Tensor:
        """Q-net inputs 15-16 in the paper's order (left, right), over the bound: [-1, 1]."""
        u_q = np.asarray(u_q, dtype=np.float32)
        return torch.as_tensor(u_q[..., ::-1].copy() / self.bound)

    def q_grid(self, state: torch.Tensor) -> torch.Tensor:
        """(objectives, candidates) Q values over the action grid."""
        return self.net.q_grid(self.net.state_part(state), self._grid_inputs)

    def greedy(self, q_grid: torch.Tensor, behaviour: int) -> np.ndarray:
        """Behaviour's argmax torque pair on the grid (first of ties)."""
        return self.grid[int(torch.argmax(q_grid[behaviour]))]

    def explore(self, u_opt: np.ndarray, reward: float) -> np.ndarray:
        """Step 8: u_opt + N(0, sigma_max / (1 + e^r)), clipped to the box."""
        sigma = self.sigma_max / (1.0 + math.exp(min(reward, 50.0)))
        return np.clip(u_opt + self.rng.normal(0.0, sigma, size=2), -self.bound, self.bound)

    def random_action(self) -> np.ndarray:
        """A random-behaviour trial's torque: uniform over the box."""
        return self.rng.uniform(-self.bound, self.bound, size=2)

    def update(self, state: torch.Tensor, u_q: np.ndarray, reward: np.ndarray, next_max: torch.Tensor, terminal: bool, behaviour: int) -> torch.Tensor:
        """Steps 6-7 for every learning component; returns the TD errors."""
        target = torch.as_tensor(reward, dtype=torch.float32)
        if not terminal:
            target = target + self._gammas * next_max
        return self.net.td_update(state, self.action_inputs(u_q), target, self.cfg.lr, self._masks[behaviour])

    # -- checkpoints ------------------------------------------------------------------------

    def state_dict(self) -> dict:
        return {"net": {k: v.clone() for k, v in self.net.parameters().items()}, "rng": self.rng.bit_generator.state}

    def load_state_dict(self, state: dict) -> None:
        self.net.load_parameters(state["net"])
        self.rng.bit_generator.state = state["rng"]
