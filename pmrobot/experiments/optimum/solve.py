"""A reference optimum per world: the best the robot could do, by trajectory optimisation on the exact
model (`pmrobot optimum`; CasADi with IPOPT, the `optimum` extra).

Direct multiple shooting over the environment's own discretisation:

- the state `[x, y, phi, v, phidot]` moves by the paper's state-space model, exact over each control
  step of `dt` (zero-order hold; the position by Gauss-Legendre quadrature, as `pmrobot.physics.reference`);
  a shooting interval holds its torques for `hold` control steps;
- the terrain scale under each wheel multiplies that wheel's torque, read at each control step's start,
  as the simulation reads it;
- after every control step the footprint clears obstacles and walls by `clearance_margin_m`;
- the torques stay in the box |u| <= `torque_bound` on each wheel: the controller's forward torque plus
  the Q-net's bound, what a behaviour drives on a straight;
- the last step ends inside the target disc, `arrival_margin_m` within its edge.

The objectives: `hasty`, the fewest control steps (a bisection over the horizon; the least energy
among them); `energy`, the least energy, sum of (|u_r| + |u_l|) dt, within the time limit (with a
standby draw, which charges every step, the best of a few horizons around the economical speed); `safe`,
the largest minimum distance from danger within the time limit (negative: the deepest point inside
danger made as shallow as it can be; then the least time in danger).

Two passes. First the terrain is a smoothed raster, so that the solver can move the route off costly
ground; then the scales the regions give along that route, step by step, are held fixed and the
problem solved again, until they no longer change. The solution's torques are then driven open loop
in the pymunk simulation, and the replay's figures are the optimum's; the exact model's are kept
beside them (`model`) as a check. Each solve starts from the route down the objective's cost-to-go
field (`terrain` for energy and hasty, `safe` for safe).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

import numpy as np

from pmrobot.env.fields import clearance_of, danger_distance_of, grid_points, terrain_scale_of
from pmrobot.env.rewards import electrical_energy
from pmrobot.env.settings import EnvConfig, economical_speed, plain_energy_per_metre, time_limit, world_fields
from pmrobot.physics.reference import ReferenceModel, expm, state_matrices, steady_speed
from pmrobot.physics.simulation import Simulation
from pmrobot.world.worldfile import World

OPTIMUM_OBJECTIVES = ("energy", "hasty", "safe")
ROUTE_FIELDS = {"energy": "terrain", "hasty": "terrain", "safe": "safe"}
ARRIVAL_SLACK_M = 1e-4
"""plans end this much further inside the target disc, whatever the quadrature's last digits"""
MAX_RASTER_NODES = 250_000
"""the rasters of clearance, terrain and danger are coarsened to keep at most this many nodes"""


class OptimumUnavailable(Exception):
    """CasADi is not installed (it comes with the `optimum` extra)."""


class NoPlan(Exception):
    """The solver found no plan that arrives (on the exact terrain, within the time limit)."""


@dataclass(frozen=True)
class OptimumSettings:
    torque_bound: float = 0.016
    """|u| on each wheel [torque units]: the controller's forward torque plus the Q-net's bound"""
    max_intervals: int = 150
    """shooting intervals at most; a longer horizon holds each interval's torques for several steps"""
    clearance_margin_m: float = 0.03
    """the footprint keeps this much more than its radius from obstacles and walls [m]"""
    arrival_margin_m: float = 0.03
    """the last step ends this far inside the target disc's edge [m]"""
    raster_m: float = 0.1
    """node spacing of the rasters the first pass reads clearance, terrain and danger from [m]"""
    terrain_passes: int = 3
    """solves with the exact terrain held fixed along the route, at most"""
    schedule_margin_m: float = 0.01
    """with the terrain held fixed, each wheel stays this far inside (or outside) the region it is on [m]"""
    quadrature_nodes: int = 6
    """Gauss-Legendre nodes of the position's integral over a control step"""
    max_iter: int = 1500
    """IPOPT iterations per solve"""


def settings_for(cfg: EnvConfig, **changes) -> OptimumSettings:
    """The settings whose torque box is this configuration's: forward torque plus the Q-net's bound."""
    from pmrobot.experiments.optimum.gaps import torque_box

    return OptimumSettings(torque_bound=torque_box(cfg), **changes)


def _casadi():
    try:
        import casadi
    except ImportError:
        raise OptimumUnavailable("the reference optimum needs CasADi: pip install 'pmrobot[optimum]'") from None
    return casadi


# -- the exact model, symbolic ---------------------------------------------------------------------


def _step_function(ca, world: World, dt: float, nodes: int):
    """step(X, U, S) -> next X: one control step of the exact model, torques U scaled by S per wheel."""
    a, b = state_matrices(world.robot)
    aug = np.zeros((5, 5))
    aug[:3, :3], aug[:3, 3:] = a, b
    full = expm(aug * dt)
    gl_nodes, gl_weights = np.polynomial.legendre.leggauss(nodes)
    taus, weights = 0.5 * dt * (gl_nodes + 1.0), 0.5 * dt * gl_weights
    X, U, S = ca.SX.sym("x", 5), ca.SX.sym("u", 2), ca.SX.sym("s", 2)
    dyn = ca.vertcat(X[3], X[2], X[4])
    us = U * S
    x, y = X[0], X[1]
    for tau, w in zip(taus, weights):
        inner = expm(aug * tau)
        mid = ca.mtimes(ca.DM(inner[:3, :3]), dyn) + ca.mtimes(ca.DM(inner[:3, 3:]), us)
        x = x + w * mid[0] * ca.cos(mid[1])
        y = y + w * mid[0] * ca.sin(mid[1])
    nxt = ca.mtimes(ca.DM(full[:3, :3]), dyn) + ca.mtimes(ca.DM(full[:3, 3:]), us)
    return ca.Function("step", [X, U, S], [ca.vertcat(x, y, nxt[1], nxt[0], nxt[2])])


def wheel_points(world: World, state: np.ndarray) -> np.ndarray:
    """(2, 2): the (right, left) wheel contact points of a state row, as the simulation places them."""
    x, y, phi = state[0], state[1], state[2]
    ox, oy = -math.sin(phi) * world.robot.half_track, math.cos(phi) * world.robot.half_track
    return np.array([[x - ox, y - oy], [x + ox, y + oy]])


class _Rasters:
    """Clearance, smoothed terrain scale and signed danger distance on a grid, as CasADi B-splines."""

    def __init__(self, ca, world: World, spacing: float):
        from scipy.ndimage import gaussian_filter

        xs, ys, points = grid_points(world, spacing, MAX_RASTER_NODES)
        nx, ny = len(xs), len(ys)
        grid = [xs.tolist(), ys.tolist()]

        def spline(name: str, values: np.ndarray):
            return ca.interpolant(name, "bspline", grid, values.ravel().tolist())

        self.clearance = spline("clearance", clearance_of(world, points).reshape(ny, nx))
        scale = terrain_scale_of(world, points).reshape(ny, nx)
        self.scale = spline("scale", gaussian_filter(scale, sigma=1.0, mode="nearest"))
        self.danger = None
        if world.of_kind("danger"):
            self.danger = spline("danger", self._signed(world.of_kind("danger"), points).reshape(ny, nx))
        # Per terrain level c < 1: the signed distance to where the scale is c or lower (negative inside).
        self.levels = sorted({r.torque_scale for r in world.regions if r.kind != "obstacle" and r.torque_scale < 1.0})
        self.level_distance = {}
        for c in self.levels:
            regions = [r for r in world.regions if r.kind != "obstacle" and r.torque_scale <= c]
            self.level_distance[c] = spline(f"level{len(self.level_distance)}", self._signed(regions, points).reshape(ny, nx))

    @staticmethod
    def _signed(regions, points: np.ndarray) -> np.ndarray:
        """The signed distance to the union of the regions (negative inside; its zero is the union's edge)."""
        return np.min([r.signed_distances(points) for r in regions], axis=0)


# -- one solve ------------------------------------------------------------------------------------


@dataclass
class Plan:
    """Torques per shooting interval and the interval lengths in control steps."""

    states: np.ndarray  # (5, K+1) at the interval boundaries
    torques: np.ndarray  # (2, K)
    lengths: list[int]
    step_states: np.ndarray | None = None  # (5, N) at each control step's start
    solved: bool = True

    def per_step(self) -> np.ndarray:
        """(N, 2): the torques of every control step."""
        return np.repeat(self.torques.T, self.lengths, axis=0)


def _lengths(steps: int, max_intervals: int) -> list[int]:
    hold = max(1, math.ceil(steps / max_intervals))
    full, rest = divmod(steps, hold)
    return [hold] * full + ([rest] if rest else [])


class _Problem:
    """The shooting problems of one world: built once, solved for several horizons and objectives."""

    def __init__(self, world: World, cfg: EnvConfig, settings: OptimumSettings):
        self.ca = ca = _casadi()
        self.world, self.cfg, self.settings = world, cfg, settings
        self.dt = cfg.dt
        self.step = _step_function(ca, world, cfg.dt, settings.quadrature_nodes)
        self.rasters = _Rasters(ca, world, settings.raster_m)
        self.model = ReferenceModel(world.robot, cfg.dt)
        self._smooth_cache: dict[int, object] = {}
        self._fixed_cache: dict[int, object] = {}
        self.start = np.array([*world.start_position, math.radians(world.start_heading_deg), 0.0, 0.0])
        self.per_torque = steady_speed(world.robot, 1.0, 1.0)[0]  # steady speed per unit torque on both wheels
        # The objectives' weights were set for torque-seconds; another measure is scaled to them, a metre
        # of plain ground at the cruising speed costing the same.
        cruise = self.per_torque * cfg.controller.forward_torque
        self.energy_scale = plain_energy_per_metre(replace(cfg, energy_measure="torque"), world.robot, cruise) / plain_energy_per_metre(cfg, world.robot, cruise)

    def _interval(self, length: int, fixed: bool):
        """I(X, U[, S]) -> (X after `length` steps, (5, length) states at each step's start, (2, length)
        positions after each step)."""
        ca, cache = self.ca, self._fixed_cache if fixed else self._smooth_cache
        if length in cache:
            return cache[length]
        X, U = ca.MX.sym("x", 5), ca.MX.sym("u", 2)
        S = ca.MX.sym("s", 2, length)
        track = self.world.robot.half_track
        x, starts, positions = X, [], []
        for i in range(length):
            starts.append(x)
            if fixed:
                s = S[:, i]
            else:
                ox, oy = -ca.sin(x[2]) * track, ca.cos(x[2]) * track
                s = ca.vertcat(self.rasters.scale(ca.vertcat(x[0] - ox, x[1] - oy)), self.rasters.scale(ca.vertcat(x[0] + ox, x[1] + oy)))
            x = self.step(x, U, s)
            positions.append(x[:2])
        inputs = [X, U, S] if fixed else [X, U]
        fn = ca.Function(f"interval{length}{'f' if fixed else 's'}", inputs, [x, ca.horzcat(*starts), ca.horzcat(*positions)])
        cache[length] = fn
        return fn

    def _hold_schedule(self, opti, starts, schedule: np.ndarray) -> None:
        """Keep every wheel on the terrain `schedule` (N, 2) says it is on, `schedule_margin_m` inside."""
        ca, track, margin = self.ca, self.world.robot.half_track, self.settings.schedule_margin_m
        ox, oy = -ca.sin(starts[2, :]) * track, ca.cos(starts[2, :]) * track
        wheels = ca.horzcat(ca.vertcat(starts[0, :] - ox, starts[1, :] - oy), ca.vertcat(starts[0, :] + ox, starts[1, :] + oy))
        scales = np.concatenate([schedule[:, 0], schedule[:, 1]])  # the order of `wheels`' columns
        for c in self.rasters.levels:  # on level c: inside it; on higher ground: outside it
            inside = np.nonzero(np.isclose(scales, c))[0].tolist()
            lower_or_plain = np.nonzero(scales > c + 1e-9)[0].tolist()
            distance = self.rasters.level_distance[c].map(wheels.shape[1])(wheels)
            if inside:
                opti.subject_to(distance[inside] <= -margin)
            if lower_or_plain:
                opti.subject_to(distance[lower_or_plain] >= margin)

    def _energy(self, opti, Xv, Uv, Ev, starts, lengths: list[int], measure: str):
        """The energy metric of the plan (EnvConfig.energy_measure): |u| dt held per interval; or the
        electrical energy per step at the wheels' mean speeds, each wheel's positive part an epigraph."""
        ca, dt = self.ca, self.dt
        if measure != "electrical":
            return ca.sum1(ca.mtimes(Ev, ca.DM(np.array(lengths, dtype=float) * dt)))
        robot, K = self.world.robot, len(lengths)
        ends = ca.horzcat(starts[:, 1:], Xv[:, K])
        speed, yaw = 0.5 * (starts[3, :] + ends[3, :]), 0.5 * (starts[4, :] + ends[4, :])
        torques = robot.drive_gain * ca.horzcat(*[ca.repmat(Uv[:, k], 1, n) for k, n in enumerate(lengths)])
        power = opti.variable(2, starts.shape[1])
        for row, sign in ((0, 1.0), (1, -1.0)):
            tau = torques[row, :]
            opti.subject_to(power[row, :] >= tau * (speed + sign * robot.half_track * yaw) / robot.wheel_radius + tau**2 / self.cfg.motor_constant)
        opti.subject_to(ca.vec(power) >= 0)
        return ca.sum1(ca.sum2(power)) * dt

    def solve(self, objective: str, lengths: list[int], guess: Plan, schedule: np.ndarray | None = None) -> tuple[Plan, float]:
        """One solve; `objective` is 'energy', 'reach' (the least distance to the target at the end, no
        arrival constraint), or 'safe'. `schedule` (N, 2): the terrain scale under each wheel at each
        step, held fixed (each wheel kept on that terrain); without it the smoothed raster."""
        ca, st, world = self.ca, self.settings, self.world
        opti = ca.Opti()
        K = len(lengths)
        Xv, Uv = opti.variable(5, K + 1), opti.variable(2, K)
        opti.subject_to(Xv[:, 0] == self.start)
        opti.subject_to(opti.bounded(-st.torque_bound, ca.vec(Uv), st.torque_bound))
        Ev = opti.variable(2, K)
        opti.subject_to(ca.vec(Ev) >= ca.vec(Uv))
        opti.subject_to(ca.vec(Ev) >= -ca.vec(Uv))
        clear_min = world.robot.footprint_radius + st.clearance_margin_m
        starts, positions, done = [], [], 0
        for k, n in enumerate(lengths):
            if schedule is not None:
                end, first, pos = self._interval(n, True)(Xv[:, k], Uv[:, k], ca.DM(schedule[done : done + n].T))
            else:
                end, first, pos = self._interval(n, False)(Xv[:, k], Uv[:, k])
            done += n
            opti.subject_to(Xv[:, k + 1] == end)
            starts.append(first)
            positions.append(pos)
        starts, positions = ca.horzcat(*starts), ca.horzcat(*positions)
        opti.subject_to(ca.vec(self.rasters.clearance.map(done)(positions)) >= clear_min)
        if schedule is not None:
            self._hold_schedule(opti, starts, schedule)
        # 'reach' only regularises with the energy (its plan is a warm start and a count of steps): the
        # torque-seconds, whatever the measure, keep that solve as easy as it always was.
        measure = "torque" if objective == "reach" else self.cfg.energy_measure
        energy = self._energy(opti, Xv, Uv, Ev, starts, lengths, measure) * (1.0 if measure == "torque" else self.energy_scale)
        miss = ca.sumsqr(Xv[:2, K] - ca.DM(world.target_position))
        reach = world.target_radius - st.arrival_margin_m - ARRIVAL_SLACK_M
        if objective == "reach":
            opti.minimize(miss + 1e-6 * energy)
        else:
            opti.subject_to(miss <= reach**2)
            if objective == "energy":
                opti.minimize(energy)
            else:
                delta = opti.variable()
                opti.subject_to(ca.vec(self.rasters.danger.map(done)(positions)) >= delta)
                opti.subject_to(delta <= 20.0)
                opti.minimize(-delta + 1e-2 * energy)
                opti.set_initial(delta, 0.0)
        opti.set_initial(Xv, guess.states)
        opti.set_initial(Uv, guess.torques)
        opti.set_initial(Ev, np.abs(guess.torques))
        opti.solver("ipopt", {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.max_iter": st.max_iter})
        try:
            sol = opti.solve()
            value, solved = sol.value, True
        except RuntimeError:
            value, solved = opti.debug.value, False
        plan = Plan(
            np.asarray(value(Xv)).reshape(5, K + 1),
            np.clip(np.asarray(value(Uv)).reshape(2, K), -st.torque_bound, st.torque_bound),
            list(lengths),
            np.asarray(value(starts)).reshape(5, done),
            solved,
        )
        return plan, float(np.sqrt(value(miss)))

    def schedule(self, plan: Plan) -> np.ndarray:
        """(N, 2): the exact terrain scale under each wheel at the start of each of the plan's steps."""
        return np.array([terrain_scale_of(self.world, wheel_points(self.world, state)) for state in plan.step_states.T])

    # -- guesses and rollouts --------------------------------------------------------------------

    def route(self, objective: str) -> np.ndarray:
        """(M, 2): the route down the objective's cost-to-go field from the start to the target disc."""
        fields = world_fields(self.cfg, self.world)
        name, point = ROUTE_FIELDS[objective], np.array(self.world.start_position, dtype=float)
        points, target = [point], np.array(self.world.target_position)
        step = 0.5 * min(fields.hx, fields.hy) + 0.02
        for _ in range(200_000):
            if np.linalg.norm(point - target) <= self.world.target_radius * 0.5:
                break
            _, gx, gy = fields.sample(name, (float(point[0]), float(point[1])))
            norm = math.hypot(gx, gy) or 1.0
            point = point - step * np.array([gx, gy]) / norm
            points.append(point)
        points.append(target)
        return np.array(points)

    def guess(self, route: np.ndarray, lengths: list[int]) -> Plan:
        """A plan along `route` at constant speed, arriving after sum(lengths) steps."""
        seg = np.linalg.norm(np.diff(route, axis=0), axis=1)
        arc = np.concatenate([[0.0], np.cumsum(seg)])
        total_t = sum(lengths) * self.dt
        speed = arc[-1] / total_t
        times = np.concatenate([[0.0], np.cumsum(lengths)]) * self.dt
        s = np.minimum(speed * times, arc[-1])
        xs, ys = np.interp(s, arc, route[:, 0]), np.interp(s, arc, route[:, 1])
        heading = np.unwrap(np.arctan2(np.diff(route[:, 1]), np.diff(route[:, 0])))
        heading = np.concatenate([heading, heading[-1:]])
        phi = np.interp(s, arc, heading)
        phi[0] = self.start[2] + (phi[0] - self.start[2] + math.pi) % (2 * math.pi) - math.pi
        yaw = np.gradient(phi, times) if len(times) > 1 else np.zeros_like(phi)
        states = np.vstack([xs, ys, phi, np.full_like(xs, speed), yaw])
        states[3:, 0] = 0.0
        torque = min(speed / self.per_torque, self.settings.torque_bound)
        return Plan(states, np.full((2, len(lengths)), torque), list(lengths))

    def resampled(self, plan: Plan, lengths: list[int]) -> Plan:
        """`plan` stretched in time over a new horizon (a warm start for a neighbouring horizon)."""
        old_t = np.concatenate([[0.0], np.cumsum(plan.lengths)]) / sum(plan.lengths)
        new_t = np.concatenate([[0.0], np.cumsum(lengths)]) / sum(lengths)
        states = np.vstack([np.interp(new_t, old_t, row) for row in plan.states])
        mid_old, mid_new = 0.5 * (old_t[1:] + old_t[:-1]), 0.5 * (new_t[1:] + new_t[:-1])
        torques = np.vstack([np.interp(mid_new, mid_old, row) for row in plan.torques])
        return Plan(states, torques, list(lengths))

    def exact_rollout(self, torques: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The exact model under these per-step torques, the terrain read from the regions at each step's
        start: (states (N+1, 5), scales (N, 2)). The model knows no obstacles."""
        states = np.empty((len(torques) + 1, 5))
        scales = np.empty((len(torques), 2))
        states[0] = self.start
        for i, u in enumerate(torques):
            scales[i] = terrain_scale_of(self.world, wheel_points(self.world, states[i]))
            states[i + 1] = self.model.step(states[i], u, scales[i])
        return states, scales


# -- figures --------------------------------------------------------------------------------------


def trajectory_energy(world: World, cfg: EnvConfig, torques: np.ndarray, speeds: np.ndarray) -> float:
    """The energy metric of `torques` (N, 2), as the environment adds it up; `speeds` (N + 1, 2) are
    the forward speed and the yaw rate before each step and after the last (electrical only)."""
    torques = np.asarray(torques, dtype=float)
    if cfg.energy_measure != "electrical":
        return float(np.abs(torques).sum() * cfg.dt)
    robot = world.robot
    wheels = np.stack([speeds[:, 0] + robot.half_track * speeds[:, 1], speeds[:, 0] - robot.half_track * speeds[:, 1]], axis=1)
    mean = 0.5 * (wheels[1:] + wheels[:-1])
    motors = sum(electrical_energy(u[0], u[1], m[0], m[1], cfg.dt, robot.drive_gain, robot.wheel_radius, cfg.motor_constant) for u, m in zip(torques, mean))
    return float(motors + cfg.standby_power * cfg.dt * len(torques))


def _figures(world: World, cfg: EnvConfig, torques: np.ndarray, positions: np.ndarray, collisions: int, speeds: np.ndarray | None = None) -> dict:
    """Episode figures of a trajectory, as the environment measures them (arrival ends it; the exposure
    is the path weighted by e^(-d / safe_danger_length_m), d the distance from danger after each step;
    `speeds`, see `trajectory_energy`)."""
    dt = cfg.dt
    target = np.asarray(world.target_position)
    arrived = np.nonzero(np.linalg.norm(positions[1:] - target, axis=1) <= world.target_radius)[0]
    steps = int(arrived[0]) + 1 if len(arrived) else len(torques)
    path = positions[: steps + 1]
    danger = danger_distance_of(world, path[1:])
    lengths = np.linalg.norm(np.diff(path, axis=0), axis=1)
    exposure = float((lengths * np.exp(-danger / cfg.rewards.safe_danger_length_m)).sum())
    return {
        "reached": bool(len(arrived)),
        "time_s": round(steps * dt, 6),
        "energy": round(trajectory_energy(world, cfg, torques[:steps], None if speeds is None else speeds[: steps + 1]), 6),
        "danger_time_s": round(float((danger == 0.0).sum() * dt), 6),
        "min_danger_distance_m": round(float(danger.min()), 6) if np.isfinite(danger).all() else None,
        "collisions": int(collisions),
        "path_length_m": round(float(lengths.sum()), 6),
        "exposure_m": round(exposure, 6),
    }


def replay(world: World, cfg: EnvConfig, torques: np.ndarray) -> dict:
    """The torques driven open loop in the pymunk simulation, stopped at arrival: the episode's figures."""
    return replay_path(world, cfg, torques)[0]


def replay_path(world: World, cfg: EnvConfig, torques) -> tuple[dict, np.ndarray]:
    """`replay`'s figures and the path it drove, (steps + 1, 2) positions."""
    sim = Simulation(world, dt=cfg.dt, substeps=cfg.substeps, adaptive=cfg.adaptive_substeps)
    positions, speeds = [sim.position], [(sim.speed, sim.yaw_rate)]
    target = world.target_position
    used = 0
    for u_r, u_l in torques:
        sim.step(float(u_r), float(u_l))
        positions.append(sim.position)
        speeds.append((sim.speed, sim.yaw_rate))
        used += 1
        if math.dist(sim.position, target) <= world.target_radius:
            break
    positions = np.array(positions)
    return _figures(world, cfg, np.asarray(torques[:used]), positions, sim.collisions, np.array(speeds)), positions


def _score(objective: str, m: dict) -> tuple:
    own = {"energy": (m["energy"],), "hasty": (m["time_s"], m["energy"]), "safe": (m["danger_time_s"], -(m["min_danger_distance_m"] or 0.0))}
    return (not m["reached"], *own[objective])


# -- the three objectives -------------------------------------------------------------------------


def _refine(problem: _Problem, objective: str, plan: Plan) -> tuple[Plan, dict] | None:
    """Hold the exact terrain along the plan fixed (each wheel kept on its ground) and solve again,
    until the terrain under the wheels no longer changes: the best such plan whose exact rollout
    arrives, with that rollout's figures; None if none does."""
    goal = "energy" if objective == "hasty" else objective
    best = None
    for _ in range(problem.settings.terrain_passes):
        schedule = problem.schedule(plan)
        candidate, _ = problem.solve(goal, plan.lengths, plan, schedule)
        torques = candidate.per_step()
        states, _ = problem.exact_rollout(torques)
        figures = _figures(problem.world, problem.cfg, torques, states[:, :2], 0, states[:, 3:5])
        if candidate.solved and figures["reached"] and (best is None or _score(objective, figures) < _score(objective, best[1])):
            best = (candidate, figures)
        if candidate.solved and np.array_equal(problem.schedule(candidate), schedule):
            break
        plan = candidate
    return best


def _fewest_steps(problem: _Problem, route: np.ndarray, limit_steps: int) -> Plan:
    """The least horizon whose first pass reaches the target disc, by bisection."""
    st, world = problem.settings, problem.world
    reach = world.target_radius - st.arrival_margin_m - ARRIVAL_SLACK_M + 1e-8  # the solve's own target, met
    # A lower bound: the straight line at the top torque from rest.
    distance = math.dist(world.start_position, world.target_position) - reach
    state, low = np.array([0.0, 0.0, 0.0, 0.0, 0.0]), 0
    while state[0] < distance and low < limit_steps:
        state = problem.model.step(state, (st.torque_bound, st.torque_bound))
        low += 1
    top_speed = st.torque_bound * problem.per_torque
    length = float(np.linalg.norm(np.diff(route, axis=0), axis=1).sum())
    high = min(limit_steps, max(low + 1, math.ceil((length / top_speed + 1.5) / problem.dt)))
    feasible: Plan | None = None

    def attempt(steps: int, warm: Plan | None) -> Plan | None:
        lengths = _lengths(steps, st.max_intervals)
        start = problem.resampled(warm, lengths) if warm is not None else problem.guess(route, lengths)
        plan, miss = problem.solve("reach", lengths, start)
        return plan if miss <= reach else None

    while feasible is None:
        feasible = attempt(high, None)
        if feasible is None:
            if high >= limit_steps:
                raise NoPlan(f"{world.name}: no hasty plan reaches the target within the time limit ({limit_steps} steps)")
            low, high = high + 1, min(limit_steps, 2 * high)
    best = feasible
    while low < high:
        mid = (low + high) // 2
        plan = attempt(mid, best)
        if plan is None:
            low = mid + 1
        else:
            best, high = plan, mid
    return best


ECONOMY_FACTORS = (0.7, 0.85, 1.0, 1.2, 1.45)
"""with a standby draw, the least-energy horizons tried: the route's length at these multiples of the
most economical speed (`economical_speed`), each solved and refined, the best kept"""


def _horizons(problem: _Problem, objective: str, route: np.ndarray, limit_steps: int) -> list[int]:
    """The horizons an objective within the time limit is solved over: the limit; or, for the least
    energy with a standby draw, which charges every step and so is not least at the limit, those
    ECONOMY_FACTORS give (the best found among them, not a search to the step)."""
    if objective != "energy" or problem.cfg.standby_power <= 0:
        return [limit_steps]
    length = float(np.linalg.norm(np.diff(route, axis=0), axis=1).sum())
    speed = economical_speed(problem.cfg, problem.world.robot)
    return sorted({min(limit_steps, max(2, math.ceil((length / (speed * f) + 1.0) / problem.dt))) for f in ECONOMY_FACTORS})


def solve_objective(problem: _Problem, objective: str) -> dict:
    """One objective's optimum: its figures in pymunk (`replay`) and in the exact model (`model`)."""
    world, cfg = problem.world, problem.cfg
    limit_steps = int(round(time_limit(cfg, world, world_fields(cfg, world)) / cfg.dt))
    route = problem.route(objective)
    refined = None
    if objective == "hasty":
        fewest = _fewest_steps(problem, route, limit_steps)
        steps = sum(fewest.lengths)
        for extra in range(4):  # the first pass's fewest steps, or a step or three more on the exact terrain
            lengths = _lengths(min(limit_steps, steps + extra), problem.settings.max_intervals)
            plan, _ = problem.solve("energy", lengths, problem.resampled(fewest, lengths))
            refined = _refine(problem, objective, plan)
            if refined is not None:
                break
    else:
        for steps in _horizons(problem, objective, route, limit_steps):
            lengths = _lengths(steps, problem.settings.max_intervals)
            plan, _ = problem.solve(objective, lengths, problem.guess(route, lengths))
            candidate = _refine(problem, objective, plan)
            if candidate is not None and (refined is None or _score(objective, candidate[1]) < _score(objective, refined[1])):
                refined = candidate
    if refined is None:
        raise NoPlan(f"{world.name}: no {objective} plan arrives on the exact terrain")
    plan, model = refined
    torques = plan.per_step()
    replayed = replay(world, cfg, torques)
    return {"objective": objective, **replayed, "model": model, "replay_agrees": agrees(replayed, model), "hold_steps": plan.lengths[0],
            "torques": torques.round(9).tolist()}


REPLAY_TOLERANCE = 0.02
"""the pymunk replay must reproduce the model's time and energy to 2 %, arriving without a contact"""


def agrees(replayed: dict, model: dict) -> bool:
    return (
        replayed["reached"] and replayed["collisions"] == 0
        and abs(replayed["time_s"] - model["time_s"]) <= REPLAY_TOLERANCE * model["time_s"]
        and abs(replayed["energy"] - model["energy"]) <= REPLAY_TOLERANCE * model["energy"]
    )


def optimum(world: World, cfg: EnvConfig, settings: OptimumSettings | None = None, objectives=OPTIMUM_OBJECTIVES) -> dict:
    """{"world", "settings", objective: its optimum} for each objective (safe only where there is danger)."""
    settings = settings or settings_for(cfg)
    problem = _Problem(world, cfg, settings)
    from pmrobot.experiments.optimum.gaps import energy_key, fingerprint

    limit = time_limit(cfg, world, world_fields(cfg, world))
    out = {"world": world.name, "fingerprint": fingerprint(world), "settings": asdict(settings), "dt": cfg.dt, "time_limit_s": round(limit, 6), **energy_key(cfg)}
    for objective in objectives:
        if objective == "safe" and problem.rasters.danger is None:
            out["no_danger"] = True
            continue
        out[objective] = solve_objective(problem, objective)
    return out


def format_optimum(result: dict) -> str:
    """The optimum as a table: one row per objective, the pymunk replay's figures and the model's gap."""
    st = result["settings"]
    lines = [
        f"reference optimum of '{result['world']}': |u| <= {st['torque_bound']:g} per wheel, dt {result['dt']:g} s, "
        f"footprint + {st['clearance_margin_m']:g} m, driven open loop in pymunk",
        f"{'objective':<10}{'reached':>8}{'time [s]':>10}{'energy':>9}{'danger [s]':>11}{'min d_da [m]':>13}{'collisions':>11}{'path [m]':>9}"
        f"{'vs model: time':>16}{'energy':>8}",
    ]
    for name in OPTIMUM_OBJECTIVES:
        if name not in result:
            if name == "safe" and result.get("no_danger"):
                lines.append(f"{name:<10}  (no danger in this world)")
            continue
        m, model = result[name], result[name]["model"]
        d = m["min_danger_distance_m"]
        d_time = 100 * (m["time_s"] / model["time_s"] - 1)
        d_energy = 100 * (m["energy"] / model["energy"] - 1) if model["energy"] else 0.0
        lines.append(
            f"{name:<10}{'yes' if m['reached'] else 'no':>8}{m['time_s']:>10.1f}{m['energy']:>9.4g}{m['danger_time_s']:>11.1f}"
            f"{'-' if d is None else f'{d:.2f}':>13}{m['collisions']:>11d}{m['path_length_m']:>9.2f}{d_time:>+15.2f}%{d_energy:>+7.2f}%"
        )
    bad = [name for name in OPTIMUM_OBJECTIVES if name in result and not result[name]["replay_agrees"]]
    lines.append(
        f"the pymunk replay {'does NOT reproduce ' + ', '.join(bad) if bad else 'reproduces every plan'} "
        f"(arrival without contact, time and energy within {100 * REPLAY_TOLERANCE:g} % of the model's)"
    )
    return "\n".join(lines)
