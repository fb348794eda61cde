"""What the robot senses: pure functions of the simulation's read-outs.

The observation is the paper's first 14 Q-net inputs (§3.1), in the paper's order; inputs 15-16,
the wheel torques, are the candidate action the Q-net scores. Angles are relative to the heading
and wrapped to [-pi, pi). A region that does not exist (a world with fewer than two slippery
regions, or no obstacle) reads as lying `far` away, straight ahead.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from pmrobot.world.worldfile import World

OBSERVATION_NAMES = (
    "target_distance_m",
    "target_angle_rad",
    "obstacle_distance_m",
    "obstacle_angle_rad",
    "slippery1_distance_m",
    "slippery1_angle_rad",
    "slippery2_distance_m",
    "slippery2_angle_rad",
    "x_m",
    "y_m",
    "vx_m_s",
    "vy_m_s",
    "azimuth_rad",
    "azimuth_rate_rad_s",
)
DANGER_OBSERVATION_NAMES = ("danger_distance_m", "danger_angle_rad")
"""with the environment's `danger_inputs`: distance and angle to the nearest danger region, after the 14"""


TWO_PI = 2 * math.pi
"""wrap_angle's period (its expression written out where a step calls it: the same bits)"""


def wrap_angle(angle: float) -> float:
    """The same angle in [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def bearing(position: tuple[float, float], heading: float, point: tuple[float, float]) -> float:
    """Angle of `point` seen from `position`, relative to `heading` (counter-clockwise positive)."""
    return wrap_angle(math.atan2(point[1] - position[1], point[0] - position[0]) - heading)


class Readout(NamedTuple):
    """One step's read-outs of the simulation, everything the sensors and rewards use."""

    position: tuple[float, float]
    heading: float
    velocity: tuple[float, float]
    yaw_rate: float
    region_distances: tuple[tuple[float, tuple[float, float]], ...]
    """(distance, nearest point) per world region, in world order"""


def wheel_speeds(readout: Readout, half_track: float) -> tuple[float, float]:
    """(right, left) wheel ground speeds [m/s]: the forward speed plus and minus half the track times the yaw rate."""
    forward = readout.velocity[0] * math.cos(readout.heading) + readout.velocity[1] * math.sin(readout.heading)
    return forward + half_track * readout.yaw_rate, forward - half_track * readout.yaw_rate


def far_distance(world: World) -> float:
    """What an absent region reads as: the world's diagonal [m]."""
    w, h = world.size
    return math.hypot(w, h)


def observe(world: World, readout: Readout, danger: bool = False, far: float | None = None) -> np.ndarray:
    """The 14 paper inputs, in physical units (see OBSERVATION_NAMES), as float32; `danger`: then the
    distance and angle to the nearest danger region (DANGER_OBSERVATION_NAMES). A region that does not
    exist reads as lying `far` away (default: the world's diagonal)."""
    return np.asarray(observation_values(world, readout, danger, far), dtype=np.float32)


def observation_values(world: World, readout: Readout, danger: bool = False, far: float | None = None) -> list[float]:
    """`observe`'s values as a list of Python floats (the environment appends its further inputs
    and converts once). Written out for speed (it runs every step): the same values, bit for bit, as
    the nearest regions by `min` and `sorted` and the angles by `bearing`."""
    p, heading = readout.position, readout.heading
    px, py = p
    far = far_distance(world) if far is None else far
    target, d = world.target_position, readout.region_distances
    pi, atan2 = math.pi, math.atan2
    out = [math.dist(p, target), (atan2(target[1] - py, target[0] - px) - heading + pi) % TWO_PI - pi]
    obstacle = nearest_region(d, world.indices_of("obstacle"))
    first = second = None  # the two nearest slippery regions, as a stable sort by distance gives them
    for i in world.indices_of("slippery"):
        item = d[i]
        if first is None or item[0] < first[0]:
            first, second = item, first
        elif second is None or item[0] < second[0]:
            second = item
    found = [obstacle, first, second]
    if danger:
        found.append(nearest_region(d, world.indices_of("danger")))
    for k, nearest in enumerate(found):
        if nearest is None:
            out += [far, 0.0]
        else:
            dist, (qx, qy) = nearest
            out += [dist, (atan2(qy - py, qx - px) - heading + pi) % TWO_PI - pi if dist > 0 else 0.0]
        if k == 2:
            out += [px, py, readout.velocity[0], readout.velocity[1], (heading + pi) % TWO_PI - pi, readout.yaw_rate]
    return out


def nearest_region(d: tuple, indices: tuple[int, ...]) -> tuple[float, tuple[float, float]] | None:
    """The first of the nearest of the region distances d[i] (distance, nearest point) over `indices`, as
    `min` by distance picks it; None if there are none."""
    best = None
    for i in indices:
        item = d[i]
        if best is None or item[0] < best[0]:
            best = item
    return best


def observation_bounds(world: World, max_speed: float = 10.0, max_yaw_rate: float = 50.0, danger: bool = False, far: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) of every observation, for the environment's Box (`far`: what an absent region reads as)."""
    (x0, y0), (x1, y1) = world.bounds
    far = max(far_distance(world), far or 0.0)
    pi = math.pi
    low = [0, -pi, 0, -pi, 0, -pi, 0, -pi, x0, y0, -max_speed, -max_speed, -pi, -max_yaw_rate]
    high = [far, pi, far, pi, far, pi, far, pi, x1, y1, max_speed, max_speed, pi, max_yaw_rate]
    if danger:
        low, high = low + [0, -pi], high + [far, pi]
    return np.asarray(low, dtype=np.float32), np.asarray(high, dtype=np.float32)


def input_scale(world: World, speed_scale: float = 2.0, yaw_rate_scale: float = 3.0, danger: bool = False, distance_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(offset, scale) so that (observation - offset) / scale is O(1): the Q-net's inputs.

    Distances over the world's diagonal, angles over pi, position mapped to [-1, 1] across the
    bounds, velocities over `speed_scale` m/s, the yaw rate over `yaw_rate_scale` rad/s. With
    `distance_m` > 0, distances over that many metres instead and positions over it from the origin:
    the same scaling on every map (`EnvConfig.input_distance_m`).
    """
    (x0, y0), (x1, y1) = world.bounds
    far = distance_m or far_distance(world)
    pi = math.pi
    centre, half = (((x0 + x1) / 2, (y0 + y1) / 2), ((x1 - x0) / 2, (y1 - y0) / 2)) if not distance_m else ((0.0, 0.0), (distance_m, distance_m))
    offset = np.array([0, 0, 0, 0, 0, 0, 0, 0, centre[0], centre[1], 0, 0, 0, 0], dtype=np.float32)
    scale = np.array(
        [far, pi, far, pi, far, pi, far, pi, half[0], half[1], speed_scale, speed_scale, pi, yaw_rate_scale],
        dtype=np.float32,
    )
    if danger:  # the danger distance over 2 m, not the diagonal: it matters within a few metres
        offset = np.concatenate([offset, np.zeros(2, dtype=np.float32)])
        scale = np.concatenate([scale, np.array([2.0, pi], dtype=np.float32)])
    return offset, scale


def terrain_distance(world: World, position: tuple[float, float]) -> float:
    """The straight-line distance to the target, each metre on terrain of torque scale s counted as 1/s
    metres (what it costs in torque-seconds, or in time at a given torque, relative to plain ground).

    Overlapping regions each add their own surcharge (an overestimate where they overlap).
    """
    target = world.target_position
    total = math.dist(position, target)
    for region in world.regions:
        if region.kind != "obstacle":
            inside = region.length_inside(position, target)
            if inside:
                total += inside * (1.0 / region.torque_scale - 1.0)
    return total


def exposure_ahead(world: World, position: tuple[float, float], length_m: float, samples: int = 16) -> float:
    """Danger exposure along the straight line to the target: the integral of e^(-d/length_m) ds [m],
    d the distance to the nearest danger region (midpoint rule over `samples` pieces)."""
    danger = world.of_kind("danger")
    if not danger:
        return 0.0
    start, target = np.asarray(position, dtype=float), np.asarray(world.target_position, dtype=float)
    t = (np.arange(samples) + 0.5) / samples
    points = start + t[:, None] * (target - start)  # (samples, 2)
    d = np.min([region.distances(points) for region in danger], axis=0)
    return float(np.exp(-d / length_m).sum() * math.dist(position, world.target_position) / samples)
