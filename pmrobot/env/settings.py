"""`EnvConfig`, the environment's settings (the `env:` section of a training config), and what they
mean for a world: whether it needs the cost-to-go fields and which (`world_fields`), the episode's
time limit (`time_limit`), and the reward units derived from the robot (`resolve_reward_units`)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from pmrobot.env.controller import PotentialFieldConfig
from pmrobot.env.fields import FIELD_CACHE_BYTES, CostFields, FieldSettings, FieldsTooLarge, cost_fields, field_bytes, grid_counts
from pmrobot.env.rewards import RewardConfig
from pmrobot.env.sensors import far_distance, input_scale, observation_bounds
from pmrobot.physics.reference import steady_speed
from pmrobot.world.worldfile import World

FIELD_BEARINGS = ("terrain", "safe")
"""the fields whose descent bearings `field_inputs` adds to the observation, in this order"""
POSITION_INPUTS = (8, 9)
"""the observations x and y, which `EnvConfig.position_inputs: false` drops"""


@dataclass(frozen=True)
class EnvConfig:
    dt: float = 0.1
    """control step [s]: the torques are held this long"""
    substeps: int = 4
    """pymunk steps per control step when a contact is possible"""
    adaptive_substeps: bool = True
    """one pymunk step per control step when no solid is within reach (the wheel model is exact for
    any step; substeps only matter for contacts); false: always `substeps`"""
    time_limit_s: float = 0.0
    """an episode is truncated after this much simulated time [s]; 0: the larger of `time_limit_min_s`
    and `time_limit_factor` times the geodesic time at cruising speed (`time_limit`)"""
    time_limit_factor: float = 3.5
    """the automatic time limit in units of the start's terrain cost-to-go at the cruising speed"""
    time_limit_min_s: float = 40.0
    """the automatic time limit is never shorter than this [s] (40 s suits the paper's 10 m world)"""
    danger_inputs: bool = False
    """observations 15-16: distance and angle to the nearest danger region (the paper's 14 inputs say
    nothing of danger but through x and y)"""
    time_input: bool = False
    """an observation after the danger inputs: the fraction of the time limit still left (1 at the
    start, 0 when it ends the episode). Without it the limit is invisible, and an objective that gains
    by going slowly (energy) cannot tell when slow becomes too slow; with it, an episode the limit ends
    is terminal to the learner (nothing lies beyond it)"""
    field_inputs: bool = False
    """observations after those: the bearing (relative to the heading) of the steepest descent of the
    terrain and of the safe cost-to-go fields, where each objective's route goes next"""
    nearest_input: bool = False
    """an observation after those: the nearest the robot has come to danger so far this episode [m]
    (the safe score is the episode's minimum distance from danger; `rewards.safe_approach_cost` pays
    for every metre it shrinks, and a learner needs to see how far it stands to know what a step costs)"""
    input_distance_m: float = 0.0
    """0: the observed distances are scaled by the world's diagonal, positions across its bounds, and
    an absent region reads as lying a diagonal away (as the paper's inputs on one map); > 0: distances
    over this many metres and positions over it from the origin whatever the map, and an absent region
    reads as this far: inputs that mean the same on every map (training across maps, `evaluate --world`)"""
    position_inputs: bool = True
    """observations 8-9, the absolute position x, y; false drops them (the rest move up two places): a
    policy that must carry over to other starts, targets or worlds cannot lean on where it is"""
    range_beams: int = 0
    """a range sensor of this many beams, evenly round the heading (the first straight ahead), read by
    pymunk segment queries: observations after all others, each beam's distance to the first obstacle
    or wall, then each beam's distance to the first danger region (0 if the robot is in danger); 0: none"""
    range_m: float = 5.0
    """the range sensor's reach [m]: a beam that meets nothing reads this"""
    tasks: bool = False
    """a world with a `tasks:` section: every reset that names no start or target draws a training task
    (training start area and target), as a function of the reset's seed stream. False: the world's own
    start and target, whatever the file's tasks section holds"""
    field_resolution_m: float = 0.05
    """node spacing of the cost-to-go fields (pmrobot.env.fields) [m]"""
    field_max_nodes: int = 2_000_000
    """the fields keep at most this many nodes: on a larger map their resolution coarsens to fit (a
    200 x 200 m map: 0.14 m), and a map that would need nodes coarser than the robot's footprint is
    refused (about 450 bytes and 9 us of computing per node)"""
    field_margin_m: float = 0.1
    """the fields inflate the footprint by this margin against obstacles and walls [m]"""
    field_terrain_at: str = "centre"
    """the terrain and safe fields price each node's ground at the robot's 'centre' or at its
    'wheels' (half a track either side, worst heading: see pmrobot.env.fields.FieldSettings)"""
    field_danger_margin_m: float = 0.0
    """the terrain and safe fields charge danger's price this far outside each danger region as well
    [m]: the robot tracks its route only so closely, and a route that grazes danger pays for it"""
    qnet_torque_bound: float = 0.004
    """the action box U_q is [-bound, bound] on each wheel (the potential field cruises at 0.012)"""
    energy_measure: str = "torque"
    """what the energy metric adds up: 'torque', the commanded torque-seconds (|u_r| + |u_l|) dt (the
    paper's eq. 6 prices |u|); or 'electrical', the motors' electrical energy [J], shaft power plus
    copper loss (`electrical_energy`), in which driving faster costs more per metre"""
    motor_constant: float = 0.15
    """electrical only: K = K_t^2 / R of each motor [(N m)^2 / W]; copper loss is (k u)^2 / K. At the
    default, the cruising torque 0.012 loses a third of its shaft power in the windings (75 % efficient)"""
    standby_power: float = 0.0
    """electrical only: the power [W] the robot draws whenever it is on (onboard computer, sensors,
    motor drivers), added to every step's energy. With it a slow metre costs more than a brisk one,
    so there is a most economical speed between a crawl and the fastest (docs/deviations.md)"""
    controller: PotentialFieldConfig = field(default_factory=PotentialFieldConfig)
    rewards: RewardConfig = field(default_factory=RewardConfig)


def observation_layout(cfg: EnvConfig, world: World) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(low, high, offset, scale) of every observation this configuration gives, in the order
    `WorldEnv` appends them: the environment's Box and the learner's input normalisation,
    (observation - offset) / scale = O(1), from one list so that they cannot drift apart."""
    far = cfg.input_distance_m or None
    low, high = observation_bounds(world, danger=cfg.danger_inputs, far=far)
    offset, scale = input_scale(world, danger=cfg.danger_inputs, distance_m=cfg.input_distance_m)
    columns = [(low, high, offset, scale)]
    if not cfg.position_inputs:
        columns = [tuple(np.delete(c, POSITION_INPUTS) for c in columns[0])]
    if cfg.time_input:  # the fraction of time left, to [-1, 1]
        columns.append(([0.0], [1.0], [0.5], [0.5]))
    if cfg.field_inputs:
        n = len(FIELD_BEARINGS)
        columns.append(([-math.pi] * n, [math.pi] * n, [0.0] * n, [math.pi] * n))
    if cfg.nearest_input:  # over 2 m, as the danger distance
        columns.append(([0.0], [max(far_distance(world), cfg.input_distance_m)], [0.0], [2.0]))
    if cfg.range_beams:  # the beams' distances over their reach
        n = 2 * cfg.range_beams
        columns.append(([0.0] * n, [cfg.range_m] * n, [0.0] * n, [cfg.range_m] * n))
    return tuple(np.concatenate([np.asarray(c[k], dtype=np.float32) for c in columns]) for k in range(4))


def needs_fields(cfg: EnvConfig) -> bool:
    """Whether this configuration reads the cost-to-go fields (then they are computed, once a world)."""
    return (
        cfg.controller.kind == "navigation"
        or cfg.time_limit_s == 0
        or cfg.field_inputs
        or cfg.tasks
        or (cfg.rewards.recipe == "aligned" and cfg.rewards.progress == "field")
    )


def field_nodes(width: float, height: float, resolution: float) -> int:
    """The nodes of a field grid over a width x height world at this spacing (as `CostFields` lays them)."""
    nx, ny = grid_counts(width, height, resolution)
    return nx * ny


def field_resolution(cfg: EnvConfig, world: World) -> float:
    """The fields' node spacing [m]: `field_resolution_m`, or, where that would need more than
    `field_max_nodes` nodes, the finest spacing that does not. FieldsTooLarge, before anything is
    allocated, where even that is coarser than the robot's footprint radius."""
    width, height = world.size
    resolution = cfg.field_resolution_m
    wanted = field_nodes(width, height, resolution)
    if wanted <= cfg.field_max_nodes:
        return resolution
    coarse = math.sqrt(width * height / cfg.field_max_nodes)
    while field_nodes(width, height, coarse) > cfg.field_max_nodes:
        coarse *= 1.01
    footprint = world.robot.footprint_radius
    if coarse > footprint:
        raise FieldsTooLarge(world, (
            f"this {width:g} x {height:g} m world needs {wanted:.2g} cost-to-go nodes at env.field_resolution_m = {resolution:g} m "
            f"(limit env.field_max_nodes = {cfg.field_max_nodes:,}); within that limit the nodes would be {coarse:.3g} m apart, "
            f"coarser than the robot's footprint radius ({footprint:g} m). Is the map in millimetres? Draw it in metres, or set "
            f"env.field_max_nodes to {field_nodes(width, height, footprint):.2g} or more (450 bytes and 9 us per node)"
        ))
    return round(coarse, 6)


def world_fields(cfg: EnvConfig, world: World) -> CostFields:
    """The cost-to-go fields of `world` for this configuration (cached)."""
    rewards = cfg.rewards
    settings = FieldSettings(field_resolution(cfg, world), cfg.field_margin_m, rewards.safe_danger_cost, rewards.safe_danger_length_m, cfg.field_terrain_at, cfg.field_danger_margin_m)
    return cost_fields(world, settings)


def check_field_memory(cfg: EnvConfig, world: World, targets: int) -> None:
    """FieldsTooLarge, before anything is solved, if the fields of `targets` targets of `world` would not
    fit in the fields' cache (`pmrobot.env.fields.FIELD_CACHE_BYTES`): every target's fields are kept,
    so that a task's episode never waits for a solve it has done before."""
    resolution = field_resolution(cfg, world)
    width, height = world.size
    one = field_bytes(field_nodes(width, height, resolution))
    if targets * one > FIELD_CACHE_BYTES:
        fit = max(0, FIELD_CACHE_BYTES // one)
        raise FieldsTooLarge(world, (
            f"{targets:,} targets' cost-to-go fields would take {targets * one / 2**30:.1f} GiB ({one / 2**20:.0f} MB each at "
            f"env.field_resolution_m = {resolution:g} m), past the fields' limit of {FIELD_CACHE_BYTES / 2**30:.0f} GiB: use at most "
            f"{fit:,} targets, or a coarser env.field_resolution_m"
        ))


def check_set_field_memory(cfg: EnvConfig, worlds: list[World]) -> None:
    """FieldsTooLarge, before anything is solved, if the fields of every world of a training set (each
    target of its tasks section too, with `tasks`) would not fit in the fields' cache together: every
    world's fields are kept for the run, so that no trial waits for a solve done before."""
    need = 0
    for world in worlds:
        targets = len(world.tasks.targets) + 1 if cfg.tasks and world.tasks is not None else 1
        need += targets * field_bytes(field_nodes(*world.size, field_resolution(cfg, world)))
    if need > FIELD_CACHE_BYTES:
        mean = need / len(worlds)
        raise FieldsTooLarge(worlds[0], (
            f"the {len(worlds):,} worlds' cost-to-go fields would take {need / 2**30:.1f} GiB together ({mean / 2**20:.0f} MB a world on "
            f"average at env.field_resolution_m = {cfg.field_resolution_m:g} m{', every task target included' if cfg.tasks else ''}), past the "
            f"fields' limit of {FIELD_CACHE_BYTES / 2**30:.0f} GiB: train on at most about {int(FIELD_CACHE_BYTES // mean):,} of these worlds, "
            "or set a coarser env.field_resolution_m (fields take a quarter at twice the spacing)"
            + (", or env.tasks: false" if cfg.tasks else "")
        ))


def target_world(world: World, target: tuple[float, float]) -> World:
    """`world` with another target (its start unchanged): the key its fields are solved and cached by."""
    target = (float(target[0]), float(target[1]))
    return world if target == world.target_position else dataclasses.replace(world, target_position=target)


def time_limit(cfg: EnvConfig, world: World, fields: CostFields | None) -> float:
    """The episode's time limit [s]: `time_limit_s`, or (0) the larger of `time_limit_min_s` and
    `time_limit_factor` x the start's terrain cost-to-go over the controller's cruising speed."""
    if cfg.time_limit_s > 0:
        return cfg.time_limit_s
    cruise, _ = steady_speed(world.robot, cfg.controller.forward_torque, cfg.controller.forward_torque)
    return max(cfg.time_limit_min_s, cfg.time_limit_factor * fields.value("terrain", world.start_position) / cruise)


def resolve_reward_units(cfg: EnvConfig, world: World) -> RewardConfig:
    """The reward config with `reference_speed` and `energy_per_metre` derived where they are 0."""
    rewards, robot = cfg.rewards, world.robot
    cruise, _ = steady_speed(robot, cfg.controller.forward_torque, cfg.controller.forward_torque)
    return dataclasses.replace(
        rewards,
        reference_speed=rewards.reference_speed or cruise,
        energy_per_metre=rewards.energy_per_metre or plain_energy_per_metre(cfg, robot, cruise),
    )


def economical_speed(cfg: EnvConfig, robot) -> float:
    """The steady speed [m/s] on plain ground that spends the least electrical energy per metre with a
    standby draw P: per metre (both wheels) 2 (c / r^2)(1 + c / K) v + P / v, least at
    v = sqrt(P / (2 (c / r^2)(1 + c / K))). Infinite without a standby draw (then slower is cheaper)."""
    if cfg.standby_power <= 0:
        return math.inf
    c, r = robot.wheel_friction, robot.wheel_radius
    return math.sqrt(cfg.standby_power / (2 * c / r**2 * (1 + c / cfg.motor_constant)))


def plain_energy_per_metre(cfg: EnvConfig, robot, cruise: float) -> float:
    """The energy metric per metre of plain ground at the cruising speed `cruise` (steady, straight):
    torque-seconds 2c/(k r), or the electrical joules (2 (c w^2 + (k u)^2 / K) + standby) / v."""
    if cfg.energy_measure == "electrical":
        omega = cruise / robot.wheel_radius
        torque = robot.wheel_friction * omega  # the drive torque k u that holds the speed against c
        return (2 * (torque * omega + torque**2 / cfg.motor_constant) + cfg.standby_power) / cruise
    return 2 * robot.wheel_friction / (robot.drive_gain * robot.wheel_radius)
