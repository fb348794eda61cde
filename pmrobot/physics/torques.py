"""Wheel-torque grids: the discrete torque pairs [u_qr, u_ql] that the vector Q-net searches for its
argmax and that `DiscreteTorques` offers value-based agents. numpy only (no pymunk), so that the
learner can take it without the simulation."""

from __future__ import annotations

import numpy as np


def torque_grid(bound: float, size: int) -> np.ndarray:
    """The (size x size, 2) grid of [u_qr, u_ql] over [-bound, bound]^2, u_qr varying slowest."""
    levels = np.linspace(-bound, bound, size)
    u_r, u_l = np.meshgrid(levels, levels, indexing="ij")
    return np.stack([u_r.ravel(), u_l.ravel()], axis=1)
