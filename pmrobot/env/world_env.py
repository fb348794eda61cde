"""`WorldEnv`: a Gymnasium environment over a world file, with a vector reward (MO-Gymnasium style)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from pmrobot.env.controller import potential_field
from pmrobot.env.rewards import OBJECTIVES, RewardConfig, StepOutcome, electrical_energy, energy, reward_vector
from pmrobot.env.sensors import (
    TWO_PI,
    Readout,
    exposure_ahead,
    far_distance,
    nearest_region,
    observation_values,
    terrain_distance,
    wheel_speeds,
)
from pmrobot.env.settings import (
    FIELD_BEARINGS,
    POSITION_INPUTS,
    EnvConfig,
    check_field_memory,
    field_resolution,
    needs_fields,
    observation_layout,
    resolve_reward_units,
    target_world,
    time_limit,
    world_fields,
)
from pmrobot.files.yamlread import FileProblems, Problem
from pmrobot.physics.simulation import Simulation
from pmrobot.world.region import placement_problem
from pmrobot.world.worldfile import World, load_world

if TYPE_CHECKING:  # rendering loads matplotlib only when asked for
    from pmrobot.env.render import FrameRenderer


MAX_EPISODE_STEPS = 200_000
"""control steps in one episode (time limit / dt): about 20 s of computing at 10,000 steps/s"""


RESET_OPTIONS = ("start", "target", "position", "heading_deg")
"""what `reset(options=...)` takes; any other key is refused"""


class EpisodeTooLong(FileProblems):
    """An episode's time limit over its control step is more steps than MAX_EPISODE_STEPS."""

    def __init__(self, world: World, message: str):
        super().__init__([Problem(world.source, 1, 1, "env.time_limit_s", message)])


class Potentials(NamedTuple):
    """The progress potentials at one state [m] (see RewardConfig.progress)."""

    progress: float
    """the energy and hasty objectives' potential"""
    safe: float
    """the safe objective's potential"""
    exposure_ahead: float
    """danger exposure along the straight line to the target (0 unless the safe look-ahead is on)"""


NO_POTENTIALS = Potentials(0.0, 0.0, 0.0)
"""the potentials where the recipe reads none (built once: the step is hot)"""


class WorldEnv(gym.Env):
    """The differential-drive robot of Kiguchi et al. (2003) in a pymunk world.

    ## Action Space
    `Box(-b, b, (2,), float32)`, `b = qnet_torque_bound` ({bound:g} by default): the Q-net's torques
    `u_q = [u_qr, u_ql]` (right, left wheel). The environment adds the controller's `u_c` (eq. 9;
    `controller.kind`: the Khatib potential field, or the navigation function down the terrain
    cost-to-go field) and applies `u = u_c + u_q`, held for `dt` ({dt:g} s).

    ## Observation Space
    `Box(14,)`, float32, the paper's Q-net inputs 1-14 in its order; angles relative to the heading:

    | # | observation | unit | range |
    |---|---|---|---|
    | 0 | distance to the target | m | [0, diagonal] |
    | 1 | angle to the target | rad | [-pi, pi) |
    | 2 | distance to the nearest obstacle (boundary; 0 inside) | m | [0, diagonal] |
    | 3 | angle to its nearest point | rad | [-pi, pi) |
    | 4, 5 | distance, angle to the nearest slippery region | m, rad | |
    | 6, 7 | distance, angle to the second-nearest slippery region | m, rad | |
    | 8, 9 | x, y | m | the world's bounds |
    | 10, 11 | vx, vy | m/s | |
    | 12 | azimuth (heading) | rad | [-pi, pi) |
    | 13 | azimuth rate | rad/s | |

    A region the world lacks reads as the world's diagonal away, angle 0. Then, if set:
    `danger_inputs` adds the distance and angle to the nearest danger region; `time_input` the
    fraction of the time limit left, [0, 1]; `field_inputs` the bearings (relative to the heading, [-pi, pi)) of the steepest descent of the terrain and the
    safe cost-to-go fields (`pmrobot.env.fields`); `nearest_input` the nearest the robot has come to
    danger so far this episode [m]; `range_beams` N beams' distances to the first obstacle or wall,
    then the same beams' distances to danger [m], beam k at k 360/N degrees from the heading, in
    [0, `range_m`]. `position_inputs: false` drops 8 and 9 (x, y), and the rest move up two places.

    ## Rewards
    A vector `[r_energy, r_hasty, r_safe]` (float32), `reward_space = Box(-inf, inf, (3,))`,
    `reward_dim = 3`. Recipe `paper`: eqs. (5)-(8) as read; `aligned`: each objective's return is
    minus its metric plus an arrival bonus of {bonus:g} and minus {collision:g} per collision (see
    `pmrobot.env.rewards`); `progress` is the decrease of the objective's cost-to-go field over the step,
    in steps at the cruising speed, and `|dp|/step` the step's path length in the same unit.

    | # | objective | paper (eqs. 6-8) | aligned (per step) |
    |---|---|---|---|
    | 0 | energy | torque term + r_obs + e^-D + P | progress - torque spent (as metres of driving) |
    | 1 | hasty | {hasty_gain:g} (v_tar + e^-D) + r_obs | progress - 1 |
    | 2 | safe | -{danger_amp:g} e^(-{danger_decay:g} d_danger) + r_obs + e^-D | safe progress - {safe_cost:g} e^(-d_danger / {safe_length:g} m) |dp|/step |

    ## Starting State
    The world's start pose, at rest, and its target. `reset(options={{"start": [x, y, heading_deg],
    "target": [x, y]}})` runs any task (the heading may be left out; `"position"` and `"heading_deg"`
    are the older spelling of a start); any other key is refused. A target's cost-to-go fields are
    solved at its first use and kept. With `tasks=True` (`env.tasks`) on a world with a `tasks:`
    section, a reset that names neither draws a training task from `np_random` (so it is
    deterministic per seed). Otherwise nothing is random: the seed only seeds `np_random`.

    ## Episode End
    `terminated` when the robot's centre is within the target radius; `truncated` when the time
    limit of simulated time has passed first: `time_limit_s`, or by default (0) the larger of
    {min_limit:g} s and {factor:g} x the geodesic time at cruising speed (`self.time_limit_s`).

    ## Rendering
    `render_mode="rgb_array"`: `render()` returns the frame, (height, width, 3) uint8 (the world
    drawn once and cached; the robot, its trail, the terrain under its wheels, `driving` if set, the
    time and the energy so far). `"human"`: the frames in a matplotlib window at `render_fps` = 1/dt;
    without a display it warns once and draws nothing (`pmrobot.env.render`).

    ## Info
    `energy` (this step's energy metric: commanded torque-seconds, or joules with `energy_measure: electrical`), `u_c`, `u` (torques), `wheel_scales` and
    `terrain` (region name or None under the right and left wheel), `target_distance`,
    `obstacle_clearance`, `danger_distance` [m] (0 inside danger), `danger_depth` [m] (how far inside
    danger: the least distance to its edge, 0 outside), `collisions` (contacts begun this episode),
    `time_s`, `position` (x, y) [m], `heading` [rad], `speed` [m/s]. A reset's info has all but
    `energy`, `u_c` and `u`, and the task's `start` and `target`.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": round(1 / EnvConfig.dt)}
    reward_dim = len(OBJECTIVES)
    __doc__ = __doc__.format(  # the defaults, so that the spec cannot go stale
        bound=EnvConfig.qnet_torque_bound,
        dt=EnvConfig.dt,
        bonus=RewardConfig.arrival_bonus,
        collision=RewardConfig.collision_penalty,
        hasty_gain=RewardConfig.hasty_gain,
        danger_amp=RewardConfig.danger_amplitude,
        danger_decay=RewardConfig.danger_decay,
        safe_cost=RewardConfig.safe_danger_cost,
        safe_length=RewardConfig.safe_danger_length_m,
        min_limit=EnvConfig.time_limit_min_s,
        factor=EnvConfig.time_limit_factor,
    )

    def __init__(
        self, world: str | Path | World = "paper", config: EnvConfig | None = None, render_mode: str | None = None, **overrides
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.world = world if isinstance(world, World) else load_world(world)
        self.base_world = self.world
        """the world as its file has it; `world` is the running task's (its start and target)"""
        config = config or EnvConfig()
        config = dataclasses.replace(config, **overrides) if overrides else config
        self.config = cfg = dataclasses.replace(config, rewards=resolve_reward_units(config, self.world))
        self.task_set = None
        """with `tasks`: the world's TaskSet (`pmrobot.env.tasks`), which draws a training task at each reset"""
        if cfg.tasks:
            if self.world.tasks is None:
                raise ValueError(f"env.tasks is on, but world '{self.world.name}' ({self.world.source}) has no tasks section (docs/tasks.md)")
            from pmrobot.env.tasks import task_set

            check_field_memory(cfg, self.world, len(self.world.tasks.targets) + 1)
            self.task_set = task_set(self.world, field_resolution(cfg, self.world))
        self.sim = Simulation(self.world, dt=cfg.dt, substeps=cfg.substeps, adaptive=cfg.adaptive_substeps)
        b = cfg.qnet_torque_bound
        self.action_space = spaces.Box(-b, b, shape=(2,), dtype=np.float32)
        low, high, self.input_offset, self.input_scale = observation_layout(cfg, self.world)
        """input_offset, input_scale: (observation - offset) / scale is O(1), the learner's inputs"""
        if cfg.range_beams:
            self._beam_angles = (2 * math.pi * np.arange(cfg.range_beams) / cfg.range_beams).tolist()
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.reward_space = spaces.Box(-np.inf, np.inf, shape=(self.reward_dim,), dtype=np.float32)
        self.fields = world_fields(cfg, self.world) if needs_fields(cfg) else None
        self._set_time_limit()
        self._danger_inputs = cfg.danger_inputs
        self._progress = cfg.rewards.progress if cfg.rewards.recipe == "aligned" else None
        self._danger = self.world.indices_of("danger")
        self._obstacles = self.world.indices_of("obstacle")
        self._far = far_distance(self.world)
        self._observed_far = cfg.input_distance_m or None  # what an absent region reads as (None: the diagonal)
        self._readout: Readout | None = None
        self.metadata = {**type(self).metadata, "render_fps": 1 / cfg.dt}  # frames play at simulated speed
        self.render_mode = render_mode
        self.driving: str | None = None  # the behaviour in charge, if a caller says (render shows it; with
        # controller.behaviour_fields the controller steers down its objective's field)
        self._renderer = self._window = None
        self._track: dict | None = None  # what render shows: trail, energy so far, wheels' terrain
        self.fresh_physics = False
        """each reset starts from a new pymunk space (`Simulation.rebuild`): an episode then depends on
        nothing that ran before it in this environment (training's learner.trial_streams)"""

    # -- read-outs ------------------------------------------------------------------------------

    def _read(self) -> Readout:
        sim = self.sim
        position = sim.position
        return Readout(position, sim.heading, sim.velocity, sim.yaw_rate, tuple(sim.region_distances(position)))

    def _distances(self, readout: Readout) -> tuple[float, float, float]:
        """(target distance, obstacle clearance, danger distance) [m]."""
        d = readout.region_distances
        obstacle, danger = nearest_region(d, self._obstacles), nearest_region(d, self._danger)
        clearance = (self._far if obstacle is None else obstacle[0]) - self.world.robot.footprint_radius
        danger = self._far if danger is None else danger[0]
        return math.dist(readout.position, self.world.target_position), max(0.0, clearance), danger

    def _danger_depth(self, readout: Readout, danger: float) -> float:
        """How far inside danger the robot is [m]: the deepest of the danger regions it is in, each by
        the distance to its edge (0 outside danger; computed only inside, so that the step costs nothing more)."""
        if danger > 0.0:
            return 0.0
        point, regions = readout.position, self.world.regions
        return max(0.0, max(-regions[i].signed_distance(point) for i in self._danger))

    def _potentials(self, readout: Readout) -> Potentials:
        """The aligned recipe's progress potentials at `readout` (see RewardConfig.progress)."""
        progress, rewards, position = self._progress, self.config.rewards, readout.position
        if progress is None:
            return NO_POTENTIALS
        if progress == "field":
            return Potentials(self.fields.sample("terrain", position)[0], self.fields.sample("safe", position)[0], 0.0)
        target = math.dist(position, self.world.target_position)
        potential = terrain_distance(self.world, position) if progress == "terrain" else target
        ahead = exposure_ahead(self.world, position, rewards.safe_danger_length_m) if rewards.safe_lookahead else 0.0
        return Potentials(potential, target, ahead)

    def _set_time_limit(self) -> None:
        """The episode's time limit for the running task (`time_limit`), within MAX_EPISODE_STEPS."""
        cfg = self.config
        self.time_limit_s = time_limit(cfg, self.world, self.fields)
        self._max_steps = int(round(self.time_limit_s / cfg.dt))
        if self._max_steps > MAX_EPISODE_STEPS:
            raise EpisodeTooLong(self.world, (
                f"an episode of {self.time_limit_s:g} s at env.dt = {cfg.dt:g} s is {self._max_steps:,} steps (limit "
                f"{MAX_EPISODE_STEPS:,}, about {MAX_EPISODE_STEPS // 10_000} s of computing): set env.time_limit_s lower or env.dt higher"
            ))

    def _observe(self) -> np.ndarray:
        readout, cfg = self._readout, self.config
        values = observation_values(self.world, readout, self._danger_inputs, self._observed_far)
        if not cfg.position_inputs:
            for i in sorted(POSITION_INPUTS, reverse=True):
                del values[i]
        if cfg.time_input:
            values.append(1.0 - self._steps / self._max_steps)
        if cfg.field_inputs:
            position, heading, sample = readout.position, readout.heading, self.fields.sample
            for name in FIELD_BEARINGS:
                _, gx, gy = sample(name, position)
                values.append((math.atan2(-gy, -gx) - heading + math.pi) % TWO_PI - math.pi if gx or gy else 0.0)  # wrap_angle
        if cfg.nearest_input:
            values.append(self._nearest)
        if cfg.range_beams:
            heading = readout.heading
            solids, dangers = self.sim.ray_distances([angle + heading for angle in self._beam_angles], cfg.range_m)
            values += solids
            values += dangers
        return np.array(values, dtype=np.float32)

    def _task(self, options: dict) -> tuple[tuple[float, float] | None, float | None, tuple[float, float]]:
        """(start position or None, start heading [rad] or None, target) that reset's options ask for,
        checked: ValueError naming the option and what would work. With `tasks` and neither a start nor
        a target asked for, a training task drawn from `np_random`."""
        unknown = sorted(set(options) - set(RESET_OPTIONS))
        if unknown:
            raise ValueError(f"unknown reset option(s) {', '.join(map(repr, unknown))}; known: {', '.join(RESET_OPTIONS)}")
        if "start" in options and ("position" in options or "heading_deg" in options):
            raise ValueError("reset options: give 'start' as [x, y] or [x, y, heading_deg], or 'position' and 'heading_deg', not both")
        if self.task_set is not None and not {"start", "target", "position"} & set(options):
            options = self.task_set.training_task(self.np_random).options()
        base = self.base_world
        start, heading = options.get("start", options.get("position")), options.get("heading_deg")
        if start is not None:
            start = self._numbers(start, "start" if "start" in options else "position", (2, 3) if "start" in options else (2,))
            start, heading = (start[0], start[1]), start[2] if len(start) == 3 else heading
            self._check_place(start, "start", clearance=base.robot.footprint_radius)
        target = base.target_position
        if "target" in options:
            target = self._numbers(options["target"], "target", (2,))
            self._check_place(target, "target", clearance=0.0)
        if heading is not None:
            heading = math.radians(self._numbers([heading], "heading_deg", (1,))[0])
        return start, heading, target

    @staticmethod
    def _numbers(value, name: str, lengths: tuple[int, ...]) -> tuple[float, ...]:
        try:
            numbers = tuple(float(v) for v in value)
        except (TypeError, ValueError):
            numbers = ()
        if len(numbers) not in lengths or not all(math.isfinite(v) for v in numbers):
            wanted = " or ".join(f"{n} numbers" for n in lengths)
            raise ValueError(f"reset option {name!r}: expected {wanted}, got {value!r}")
        return numbers

    def _check_place(self, point: tuple[float, float], name: str, clearance: float) -> None:
        """ValueError if `point` is outside the bounds (by `clearance`) or in (within `clearance` of) an obstacle."""
        problem = placement_problem(self.base_world.bounds, self.base_world.of_kind("obstacle"), point, clearance)
        if problem is not None:
            raise ValueError(f"reset option {name!r}: {list(point)} {problem}")

    def _run_task(self, start: tuple[float, float] | None, heading: float | None, target: tuple[float, float]) -> None:
        """Make `world` the task's (start and target), with the target's fields (solved once, then cached)."""
        base = self.base_world
        world = target_world(base, target)
        if self.fields is not None and world.target_position != self.world.target_position:
            self.fields = world_fields(self.config, world)  # cached within the fields' memory limit
        if start is not None or heading is not None:
            world = dataclasses.replace(
                world,
                start_position=base.start_position if start is None else start,
                start_heading_deg=base.start_heading_deg if heading is None else math.degrees(heading),
            )
        if world != self.world:
            self.world = world
            if self.fields is not None and self.config.time_limit_s == 0:
                self._set_time_limit()

    # -- gymnasium API ---------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        start, heading, target = self._task(options or {})
        self._run_task(start, heading, target)
        if self.fresh_physics:
            self.sim.rebuild()
        self.sim.reset(position=start, heading=heading)
        self._steps = 0
        self._readout = self._read()
        self._potential = self._potentials(self._readout)
        target, clearance, danger = self._distances(self._readout)
        self._target_distance = target
        self._nearest = danger
        terrain = self.sim.last_terrain
        info = {
            "wheel_scales": tuple(1.0 if r is None else r.torque_scale for r in terrain),
            "terrain": tuple(None if r is None else r.name for r in terrain),
            "target_distance": target, "obstacle_clearance": clearance, "danger_distance": danger,
            "danger_depth": self._danger_depth(self._readout, danger), "collisions": 0, "time_s": 0.0,
            "position": self._readout.position, "heading": self._readout.heading, "speed": 0.0,
            "start": self.world.start_position if start is None else start, "target": self.world.target_position,
        }
        if self.render_mode is not None:
            x, y = self._readout.position
            self._track = {"x": [x], "y": [y], "energy": 0.0, "terrain": info["terrain"]}
            if self.render_mode == "human":
                self.render()
        return self._observe(), info

    def controller_torques(self) -> tuple[float, float]:
        """u_c at the current state, for the behaviour `driving` (see PotentialFieldConfig.behaviour_fields)."""
        return potential_field(self.config.controller, self.world, self._readout, self.fields, self.driving)

    def _energy(self, u_r: float, u_l: float, before: Readout, after: Readout) -> float:
        """The step's energy metric (EnvConfig.energy_measure); electrical at the wheels' mean ground speeds."""
        cfg = self.config
        if cfg.energy_measure != "electrical":
            return energy(u_r, u_l, cfg.dt)
        robot = self.world.robot
        right, left = (0.5 * (a + b) for a, b in zip(wheel_speeds(before, robot.half_track), wheel_speeds(after, robot.half_track)))
        return electrical_energy(u_r, u_l, right, left, cfg.dt, robot.drive_gain, robot.wheel_radius, cfg.motor_constant) + cfg.standby_power * cfg.dt

    def _kinetic(self, readout: Readout) -> float:
        """The robot's kinetic energy [J]: the body's translation and turning, and the wheels' spin."""
        robot = self.world.robot
        right, left = wheel_speeds(readout, robot.half_track)
        speed = 0.5 * (right + left)
        return 0.5 * (robot.mass * speed**2 + robot.inertia * readout.yaw_rate**2 + robot.wheel_inertia * (right**2 + left**2) / robot.wheel_radius**2)

    def step(self, action):
        if self._readout is None:
            raise RuntimeError("call reset() before step()")
        cfg = self.config
        b = cfg.qnet_torque_bound
        u_qr = min(max(float(action[0]), -b), b)
        u_ql = min(max(float(action[1]), -b), b)
        u_cr, u_cl = self.controller_torques()
        u_r, u_l = u_cr + u_qr, u_cl + u_ql
        readout_before, target_before = self._readout, self._target_distance
        position_before = readout_before.position
        potential_before = self._potential
        collisions_before = self.sim.collisions
        scales = self.sim.step(u_r, u_l)
        right, left = self.sim.last_terrain
        self._steps += 1
        self._readout = self._read()
        target, clearance, danger = self._distances(self._readout)
        self._target_distance = target
        nearest_before = self._nearest
        self._nearest = min(nearest_before, danger)
        reached = target <= self.world.target_radius
        self._potential = self._potentials(self._readout)
        potential = self._potential
        truncated = not reached and self._steps >= self._max_steps
        # Positional, one field a line: keyword arguments made the whole step 4-8 % slower (measured in
        # alternation against the previous layout); the names are StepOutcome's, in its order.
        outcome = StepOutcome(
            u_r,  # u_r
            u_l,  # u_l
            cfg.dt,  # dt
            target_before,  # target_distance_before
            target,  # target_distance
            clearance,  # obstacle_clearance
            danger,  # danger_distance
            reached,  # reached
            self.sim.collisions > collisions_before,  # collided
            potential_before.progress,  # potential_before
            potential.progress,  # potential
            math.dist(position_before, self._readout.position),  # travelled
            potential_before.safe,  # safe_potential_before
            potential.safe,  # safe_potential
            potential_before.exposure_ahead,  # exposure_ahead_before
            potential.exposure_ahead,  # exposure_ahead
            0.5 / scales[0] + 0.5 / scales[1],  # slowness
            self._energy(u_r, u_l, readout_before, self._readout),  # energy
            truncated,  # timed_out
            self._kinetic(self._readout) - self._kinetic(readout_before) if cfg.rewards.energy_credits_motion else 0.0,  # stored
            nearest_before,  # nearest_before
            self._nearest,  # nearest
        )
        reward = reward_vector(cfg.rewards, outcome)
        info = {
            "energy": outcome.energy,
            "u_c": (u_cr, u_cl),
            "u": (u_r, u_l),
            "wheel_scales": scales,
            "terrain": (None if right is None else right.name, None if left is None else left.name),
            "target_distance": target,
            "obstacle_clearance": clearance,
            "danger_distance": danger,
            "danger_depth": 0.0 if danger > 0.0 else self._danger_depth(self._readout, danger),
            "collisions": self.sim.collisions,
            "time_s": self._steps * cfg.dt,
            "position": self._readout.position,
            "heading": self._readout.heading,
            "speed": math.hypot(*self._readout.velocity),
        }
        if self._track is not None:
            track = self._track
            track["x"].append(self._readout.position[0])
            track["y"].append(self._readout.position[1])
            track["energy"] += info["energy"]
            track["terrain"] = info["terrain"]
            if self.render_mode == "human":
                self.render()
        return self._observe(), reward, reached, truncated, info

    def render(self):
        """rgb_array: the current frame, (height, width, 3) uint8. human: shows it in a window (called
        by reset and step). None without a render_mode. Set `driving` to name the behaviour shown."""
        if self.render_mode is None:
            gym.logger.warn("render() without a render_mode: make the environment with render_mode='rgb_array' or 'human'")
            return None
        if self._track is None:
            raise RuntimeError("call reset() before render()")
        from pmrobot.env.render import FrameRenderer, HumanWindow, RobotState

        if self._renderer is None:
            self._renderer = FrameRenderer(self.world)
        track = self._track
        frame = self._renderer.frame(
            RobotState(
                self._readout.position, self._readout.heading, (track["x"], track["y"]), track["terrain"], self.driving,
                self._steps * self.config.dt, track["energy"],
            )
        )
        if self.render_mode == "rgb_array":
            return frame
        if self._window is None:
            self._window = HumanWindow(self.metadata["render_fps"])
        self._window.show(frame)
        return None

    @property
    def renderer(self) -> FrameRenderer | None:
        """The frame renderer of `render_mode="rgb_array"` or `"human"`, once `render()` has drawn."""
        return self._renderer

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_renderer"] = state["_window"] = None  # a canvas is not data; the next render() draws anew
        return state

    def close(self):
        if self._window is not None:
            self._window.close()
        self._renderer = self._window = None
