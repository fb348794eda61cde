"""What an environment step vectorised over robots in numpy would cost: a probe, not an environment.

    python benchmarks/numpy_env_probe.py [ROBOTS]   (default 8; about 20 s)

Issue 4 asks 8 seeds side by side for 4x the robot steps/s of one seed. `pmrobot bench` shows that
robots that each keep their own pymunk step cannot get there (its "ceiling"). The other road is an
environment batched across robots: the wheel model, sensors, controller and rewards as numpy over
robots. This probe writes out the numpy operations such a step needs on worlds/paper.yaml (one
polygon obstacle, two circular slippery regions, one polygon danger region; the paper recipe's
rewards) and times them against the scalar `WorldEnv.step` in the same run. It leaves things out
(no pymunk step at all, free space only, no info dict, no episode bookkeeping), so its cost is a lower
bound on the real one. It does not compute the environment's numbers bit for bit; only its cost
matters here.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from pmrobot.env import WorldEnv  # noqa: E402
from pmrobot.env.sensors import wrap_angle as wrap  # noqa: E402 (works on arrays too)
from pmrobot.world.geometry import PolygonDistances  # noqa: E402


class Probe:
    def __init__(self, env: WorldEnv, robots: int):
        world, cfg, sim = env.world, env.config, env.sim
        self.n = robots
        self.target = np.asarray(world.target_position)
        (x0, y0), (x1, y1) = world.bounds
        self.low, self.high = np.array([x0, y0]), np.array([x1, y1])
        self.obstacle = PolygonDistances(world.of_kind("obstacle")[0].polygon).with_nearest
        self.danger = PolygonDistances(world.of_kind("danger")[0].polygon)
        slippery = world.of_kind("slippery")
        self.centres = np.array([r.circle[0] for r in slippery])
        self.radii = np.array([r.circle[1] for r in slippery])
        self.slippery_scale, self.danger_scale = slippery[0].torque_scale, world.of_kind("danger")[0].torque_scale
        self.footprint = world.robot.footprint_radius
        self.dt, self.bound = cfg.dt, cfg.qnet_torque_bound
        self.pf, self.rw = cfg.controller, cfg.rewards
        h, _, _, _, quadrature = sim._whole_step
        self.weights = np.array([q[0] for q in quadrature])
        self.nodes = np.array([q[1] for q in quadrature])
        self.ea = np.array([q[2] for q in quadrature])
        self.eb = np.array([q[3] for q in quadrature])
        self.gain, self.damping, self.half = sim._force_per_torque, sim._damping, sim._half_track
        self.speed_decay, self.yaw_decay = math.exp(-sim._speed_rate * h), math.exp(-sim._yaw_rate_rate * h)
        rng = np.random.default_rng(0)
        self.pos = rng.uniform(x0 + 1, x1 - 1, (robots, 2))
        self.phi = rng.uniform(-3, 3, robots)
        self.v, self.w = rng.uniform(0, 1, robots), rng.uniform(-1, 1, robots)
        self.u_q = rng.uniform(-self.bound, self.bound, (robots, 2))
        self.distance = np.sqrt(((self.target - self.pos) ** 2).sum(1))

    def repulsion(self, clearance: np.ndarray) -> np.ndarray:
        d = np.maximum(clearance, 0.05)
        return np.where(clearance < self.pf.influence_m, self.pf.repulsion_gain * (1 / d - 1 / self.pf.influence_m) / d**2, 0.0)

    def step(self):
        pos, phi, v, w = self.pos, self.phi, self.v, self.w
        # controller (eq. 9): attraction, the obstacle's and the walls' repulsions, steering
        to_target = self.target - pos
        f = to_target / np.sqrt((to_target**2).sum(1))[:, None]
        d_obstacle, nearest = self.obstacle(pos)
        away = pos - nearest
        f = f + self.repulsion(d_obstacle - self.footprint)[:, None] * away / np.sqrt((away**2).sum(1))[:, None]
        wall_distances = np.concatenate([pos - self.low, self.high - pos], 1)
        walls = self.repulsion(wall_distances - self.footprint)
        f = f + np.stack([walls[:, 0] - walls[:, 2], walls[:, 1] - walls[:, 3]], 1)
        error = wrap(np.arctan2(f[:, 1], f[:, 0]) - phi)
        forward = self.pf.forward_torque * np.maximum(0.0, np.cos(error))
        turn = self.pf.heading_gain * error - self.pf.yaw_damping * w
        u = np.stack([forward + turn, forward - turn], 1) + np.clip(self.u_q, -self.bound, self.bound)
        # terrain under the wheels
        c, s = np.cos(phi), np.sin(phi)
        offset = np.stack([-s * self.half, c * self.half], 1)
        wheels = np.concatenate([pos - offset, pos + offset])
        scale = np.ones(2 * self.n)
        for centre, radius in zip(self.centres, self.radii):
            on = ((wheels - centre) ** 2).sum(1) < radius**2
            scale = np.where(on, np.minimum(scale, self.slippery_scale), scale)
        in_danger = self.danger(wheels) == 0.0
        scale = np.where(in_danger, np.minimum(scale, self.danger_scale), scale)
        drive = self.gain * u * scale.reshape(2, self.n).T
        v_ss = drive.sum(1) / (2 * self.damping)
        w_ss = (drive[:, 0] - drive[:, 1]) * self.half / (2 * self.damping * self.half**2)
        # contact check: a solid within reach
        reach = self.dt * np.maximum(np.abs(v), np.abs(v_ss)) + 0.01 + self.footprint
        contact = (d_obstacle < reach) | (wall_distances.min(1) < reach)
        # the wheel model over one step (free space): 5-point Gauss-Legendre for the pose
        speed = v_ss[:, None] + (v - v_ss)[:, None] * self.ea
        angle = phi[:, None] + w_ss[:, None] * self.nodes + (w - w_ss)[:, None] * self.eb
        self.pos = pos = pos + np.stack([(self.weights * speed * np.cos(angle)).sum(1), (self.weights * speed * np.sin(angle)).sum(1)], 1)
        self.phi = phi = angle[:, -1]
        self.v, self.w = v_ss + (v - v_ss) * self.speed_decay, w_ss + (w - w_ss) * self.yaw_decay
        velocity = np.stack([self.v * np.cos(phi), self.v * np.sin(phi)], 1)
        # sensors: the 14 observations
        to_target = self.target - pos
        distance = np.sqrt((to_target**2).sum(1))
        target_bearing = wrap(np.arctan2(to_target[:, 1], to_target[:, 0]) - phi)
        d_obstacle, nearest = self.obstacle(pos)
        obstacle_bearing = wrap(np.arctan2(nearest[:, 1] - pos[:, 1], nearest[:, 0] - pos[:, 0]) - phi)
        delta = pos[:, None, :] - self.centres[None]
        norm = np.sqrt((delta**2).sum(-1))
        d_slippery = np.maximum(norm - self.radii, 0.0)
        points = self.centres[None] + delta / norm[..., None] * self.radii[None, :, None]
        order = np.argsort(d_slippery, 1)
        d_slippery = np.take_along_axis(d_slippery, order, 1)
        points = np.take_along_axis(points, order[..., None], 1)
        bearings = wrap(np.arctan2(points[..., 1] - pos[:, None, 1], points[..., 0] - pos[:, None, 0]) - phi[:, None])
        d_danger = self.danger(pos)
        observation = np.concatenate(
            [distance[:, None], target_bearing[:, None], d_obstacle[:, None], obstacle_bearing[:, None],
             d_slippery[:, :1], bearings[:, :1], d_slippery[:, 1:], bearings[:, 1:], pos, velocity,
             wrap(phi)[:, None], self.w[:, None]], 1).astype(np.float32)
        # the paper recipe's rewards (eqs. 5-8)
        rw = self.rw
        clearance = np.maximum(d_obstacle - self.footprint, 0.0)
        r_obs = np.where(clearance < rw.obstacle_close_m, -rw.obstacle_amplitude * np.exp(-rw.obstacle_decay * clearance), rw.obstacle_far_reward)
        attraction = np.exp(-distance)
        total = np.abs(u).sum(1)
        overpower = np.where((np.abs(u) > rw.torque_limit).any(1), rw.overpower_penalty, 0.0)
        r_energy = 4 / (1 + np.exp(np.minimum(100 * total, 700))) + r_obs + attraction + overpower
        r_hasty = rw.hasty_gain * ((self.distance - distance) / self.dt + attraction) + r_obs
        r_safe = -rw.danger_amplitude * np.exp(-rw.danger_decay * d_danger) + r_obs + attraction
        self.distance = distance
        rewards = np.stack([r_energy, r_hasty, r_safe], 1).astype(np.float32)
        return observation, rewards, distance <= 0.3, contact


def main(robots: int = 8, steps: int = 2000, repeats: int = 5) -> None:
    env = WorldEnv(ROOT / "worlds" / "paper.yaml")
    probe = Probe(env, robots)
    zero = np.zeros(2)

    def probe_us() -> float:
        start = time.perf_counter()
        for _ in range(steps):
            probe.step()
        return (time.perf_counter() - start) / steps / robots * 1e6

    def env_us() -> float:
        env.reset()
        start = time.perf_counter()
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(zero)
            if terminated or truncated:
                env.reset()
        return (time.perf_counter() - start) / steps * 1e6

    probe_us(), env_us()  # warm up
    pairs = [(probe_us(), env_us()) for _ in range(repeats)]  # in alternation: the same moment for both
    vectorised = statistics.median(p for p, _ in pairs)
    scalar = statistics.median(e for _, e in pairs)
    print(f"numpy step over {robots} robots (a lower bound): {vectorised:.1f} us per robot")
    print(f"WorldEnv.step, one robot:                 {scalar:.1f} us")
    print(f"ratio (scalar / vectorised, per robot):   {statistics.median(e / p for p, e in pairs):.2f}")
    # Would a numpy step compute what the scalar one does, bit for bit? Not where it calls exp or arctan2.
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-20, 20, 100_000), rng.uniform(-20, 20, 100_000)
    for name, vectorised_fn, scalar_fn, args in (
        ("exp", np.exp, math.exp, (x,)),
        ("arctan2", np.arctan2, math.atan2, (y, x)),
        ("sin", np.sin, math.sin, (x,)),
    ):
        differ = np.count_nonzero(vectorised_fn(*args) != np.array([scalar_fn(*a) for a in zip(*args)]))
        print(f"numpy {name} != math.{scalar_fn.__name__} on {differ / len(x):.1%} of 100,000 random inputs")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 8)
