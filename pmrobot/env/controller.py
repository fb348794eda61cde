"""The conventional controller `u_c` of eq. (9): a potential field the Q-net's torques add to.

The paper names the method and nothing else; these are ours, two kinds (`kind`):

- `navigation`: a navigation function. The robot steers down the gradient of a cost-to-go field
  (`pmrobot.env.fields`: `field: terrain`, each metre priced 1/torque_scale, or `distance`, obstacles and
  walls only; the footprint inflated either way): a potential with no local minimum, so the
  controller alone never gets trapped. The aligned recipe's.
- `khatib` (the default, the paper recipe's): a unit attraction points at the target; each obstacle (and each wall) within
  `influence_m` of the robot's footprint pushes away from its nearest point with the classic Khatib
  magnitude `repulsion_gain * (1/d - 1/influence_m) / d^2`, `d` the clearance. It has local minima
  (a concave obstacle's cup traps it).

Either way the robot steers towards the field's direction: forward torque
`forward_torque * max(0, cos(error))` on both wheels, and a differential torque
`heading_gain * error - yaw_damping * phidot` (right wheel +, left wheel -).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pmrobot.env.fields import OBJECTIVE_FIELDS, CostFields
from pmrobot.env.sensors import Readout, wrap_angle
from pmrobot.world.worldfile import World

CONTROLLER_KINDS = ("navigation", "khatib")
CONTROLLER_FIELDS = ("distance", "terrain")


@dataclass(frozen=True)
class PotentialFieldConfig:
    kind: str = "khatib"
    """'khatib' (attraction and repulsion; local minima; the paper recipe's) or 'navigation' (down a
    cost-to-go field; no local minima; the aligned recipe's)"""
    field: str = "terrain"
    """navigation: the field to steer down: 'distance' (obstacles and walls only: the learner alone
    knows terrain) or 'terrain' (each metre priced 1/torque_scale: routes round slippery and danger
    ground where that is shorter in time)"""
    forward_torque: float = 0.012
    """torque on each wheel when heading straight at the goal direction (steady speed 94x this, m/s)"""
    heading_gain: float = 0.01
    """differential torque per radian of heading error"""
    yaw_damping: float = 0.006
    """differential torque per rad/s of yaw rate (damps the turn)"""
    influence_m: float = 1.5
    """khatib: obstacles and walls repel within this clearance of the footprint [m]"""
    repulsion_gain: float = 0.5
    """khatib: strength of the repulsion, relative to the unit attraction at 1 m clearance"""
    walls: bool = True
    """khatib: walls repel as obstacles do"""
    behaviour_fields: bool = False
    """navigation: each behaviour steers down its own objective's field (energy and hasty: `terrain`,
    safe: `safe`, the terrain cost plus the danger exposure) while it drives (`WorldEnv.driving`);
    `field` when no behaviour drives (the controller alone, weighted mixtures, a user's loop that sets
    no `driving`). Cross-criticism then joins only behaviours that steer down the same field: a
    Q-net's torque means the same thing only on top of the same controller"""


def _repulsion(cfg: PotentialFieldConfig, position, clearance: float, away: tuple[float, float]) -> tuple[float, float]:
    if clearance >= cfg.influence_m:
        return 0.0, 0.0
    d = max(clearance, 0.05)  # in contact: strong, not infinite
    magnitude = cfg.repulsion_gain * (1 / d - 1 / cfg.influence_m) / (d * d)
    norm = math.hypot(*away) or 1.0
    return magnitude * away[0] / norm, magnitude * away[1] / norm


def goal_direction(cfg: PotentialFieldConfig, world: World, readout: Readout) -> tuple[float, float]:
    """The potential field's force at the robot: attraction plus repulsions (unnormalised)."""
    (px, py), (tx, ty) = readout.position, world.target_position
    distance = math.hypot(tx - px, ty - py) or 1.0
    fx, fy = (tx - px) / distance, (ty - py) / distance
    footprint = world.robot.footprint_radius
    for region, (d, (qx, qy)) in zip(world.regions, readout.region_distances):
        if region.kind == "obstacle":
            rx, ry = _repulsion(cfg, (px, py), d - footprint, (px - qx, py - qy))
            fx, fy = fx + rx, fy + ry
    if cfg.walls:
        (x0, y0), (x1, y1) = world.bounds
        for clearance, away in ((px - x0, (1, 0)), (x1 - px, (-1, 0)), (py - y0, (0, 1)), (y1 - py, (0, -1))):
            rx, ry = _repulsion(cfg, (px, py), clearance - footprint, away)
            fx, fy = fx + rx, fy + ry
    return fx, fy


def navigation_direction(fields: CostFields, readout: Readout, name: str = "distance") -> tuple[float, float]:
    """Down the gradient of field `name` (unnormalised)."""
    _, gx, gy = fields.sample(name, readout.position)
    return -gx, -gy


def steered_field(cfg: PotentialFieldConfig, behaviour: str | None = None) -> str | None:
    """The field the navigation controller steers down while `behaviour` drives (None: khatib)."""
    if cfg.kind != "navigation":
        return None
    return OBJECTIVE_FIELDS.get(behaviour, cfg.field) if cfg.behaviour_fields and behaviour else cfg.field


def potential_field(cfg: PotentialFieldConfig, world: World, readout: Readout, fields: CostFields | None = None, behaviour: str | None = None) -> tuple[float, float]:
    """The controller's torques (u_cr, u_cl) while `behaviour` drives (see `behaviour_fields`);
    `navigation` needs the world's `fields`."""
    if cfg.kind == "navigation":
        fx, fy = navigation_direction(fields, readout, steered_field(cfg, behaviour))
    else:
        fx, fy = goal_direction(cfg, world, readout)
    error = wrap_angle(math.atan2(fy, fx) - readout.heading)
    forward = cfg.forward_torque * max(0.0, math.cos(error))
    turn = cfg.heading_gain * error - cfg.yaw_damping * readout.yaw_rate
    return forward + turn, forward - turn
