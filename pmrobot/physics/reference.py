"""The paper's state-space model (§2), as an independent reference for the pymunk simulation.

State `x = [v, phi, phidot]`, input `u = [u_r, u_l]`, `xdot = A x + B diag(s) u`, where `s` is
the terrain torque scale under each wheel (docs/physics.md: the signs the extracted text lost are
restored so that forward torque speeds the robot up and `u_r > u_l` turns it counter-clockwise).

The discretisation is exact for inputs held over a step (zero-order hold, via the matrix exponential
of the augmented matrix `[[A, B], [0, 0]]`), and the position `x_dot = v cos(phi)`,
`y_dot = v sin(phi)` is integrated by Gauss-Legendre quadrature of that same exact solution inside
the step. Pure numpy; it shares no code with the simulation.
"""

from __future__ import annotations

import numpy as np

from pmrobot.world.worldfile import RobotParams

POSE_NAMES = ("x", "y", "phi", "v", "phidot")
"""Order of the columns of a state row: metres, radians, m/s, rad/s."""


def state_matrices(p: RobotParams) -> tuple[np.ndarray, np.ndarray]:
    """A (3x3) and B (3x2) of the paper's eq. (1), with the physically consistent signs."""
    m_eff = p.mass * p.wheel_radius**2 + 2 * p.wheel_inertia
    i_eff = p.inertia * p.wheel_radius**2 + 2 * p.wheel_inertia * p.half_track**2
    c, k, r, l = p.wheel_friction, p.drive_gain, p.wheel_radius, p.half_track
    a = np.array(
        [
            [-2 * c / m_eff, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -2 * c * l**2 / i_eff],
        ]
    )
    b = np.array(
        [
            [k * r / m_eff, k * r / m_eff],
            [0.0, 0.0],
            [k * r * l / i_eff, -k * r * l / i_eff],
        ]
    )
    return a, b


def expm(m: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring of a Taylor series (small dense matrices)."""
    norm = np.linalg.norm(m, ord=1)
    squarings = max(0, int(np.ceil(np.log2(norm))) + 1) if norm > 0 else 0
    scaled = m / 2.0**squarings
    result = np.eye(m.shape[0])
    term = np.eye(m.shape[0])
    for k in range(1, 30):
        term = term @ scaled / k
        result = result + term
        if np.abs(term).max() < 1e-18:
            break
    for _ in range(squarings):
        result = result @ result
    return result


def steady_speed(p: RobotParams, u_r: float, u_l: float) -> tuple[float, float]:
    """(v, phidot) the robot settles at under constant torques on free ground."""
    a, b = state_matrices(p)
    u = np.array([u_r, u_l])
    return float(-(b[0] @ u) / a[0, 0]), float(-(b[2] @ u) / a[2, 2])


class ReferenceModel:
    """Step the state-space model exactly over control steps of `dt` seconds."""

    def __init__(self, params: RobotParams, dt: float, quadrature_nodes: int = 16):
        self.params = params
        self.dt = dt
        a, b = state_matrices(params)
        aug = np.zeros((5, 5))
        aug[:3, :3], aug[:3, 3:] = a, b
        full = expm(aug * dt)
        self.ad, self.bd = full[:3, :3], full[:3, 3:]
        nodes, weights = np.polynomial.legendre.leggauss(quadrature_nodes)
        taus = 0.5 * dt * (nodes + 1.0)
        self.weights = 0.5 * dt * weights
        inner = np.stack([expm(aug * tau) for tau in taus])  # (nodes, 5, 5)
        self.ad_nodes, self.bd_nodes = inner[:, :3, :3], inner[:, :3, 3:]

    def step(self, state: np.ndarray, u: np.ndarray, scale: np.ndarray = (1.0, 1.0)) -> np.ndarray:
        """Next `[x, y, phi, v, phidot]` after holding torques `u = [u_r, u_l]` for dt.

        `scale = [s_r, s_l]` is the terrain torque scale under each wheel during the step.
        """
        x, y = state[0], state[1]
        dyn = np.array([state[3], state[2], state[4]])  # [v, phi, phidot]
        us = np.asarray(u, dtype=float) * np.asarray(scale, dtype=float)
        inner = self.ad_nodes @ dyn + self.bd_nodes @ us  # (nodes, 3)
        v, phi = inner[:, 0], inner[:, 1]
        x += float(self.weights @ (v * np.cos(phi)))
        y += float(self.weights @ (v * np.sin(phi)))
        v_next, phi_next, w_next = self.ad @ dyn + self.bd @ us
        return np.array([x, y, phi_next, v_next, w_next])

    def rollout(self, initial: np.ndarray, torques: np.ndarray, scales: np.ndarray | None = None) -> np.ndarray:
        """States (N+1, 5) from `initial` under torques (N, 2) and per-step wheel scales (N, 2)."""
        torques = np.asarray(torques, dtype=float)
        scales = np.ones_like(torques) if scales is None else np.asarray(scales, dtype=float)
        states = np.empty((len(torques) + 1, 5))
        states[0] = initial
        for i in range(len(torques)):
            states[i + 1] = self.step(states[i], torques[i], scales[i])
        return states
