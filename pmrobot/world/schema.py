"""JSON Schema of the world file (`pmrobot schema`), and the one list of its keys.

The loader in `world.py` takes its key names, required keys and descriptions from here, so the
schema an editor validates against and the checks `pmrobot check-world` runs cannot drift apart.
Geometry (self-intersection, bounds, overlap with obstacles) is beyond JSON Schema and is checked by
the loader alone.
"""

from __future__ import annotations

import copy
from typing import Any

_NUMBER = {"type": "number"}
_POINT = {
    "type": "array",
    "items": _NUMBER,
    "minItems": 2,
    "maxItems": 2,
    "description": "[x, y] in metres",
}

ROBOT_PROPERTIES: dict[str, dict[str, Any]] = {
    "mass": {"description": "M, robot mass [kg] (paper: 25.5)"},
    "inertia": {"description": "Iv, moment of inertia about the centre of gravity [kg m^2] (paper: 0.6541)"},
    "half_track": {"description": "l, distance from the centre to each wheel [m] (paper: 0.165)"},
    "wheel_radius": {"description": "r, wheel radius [m] (paper: 0.05)"},
    "wheel_inertia": {"description": "Iw, moment of inertia of one wheel [kg m^2] (paper: 0.4419e-3)"},
    "drive_gain": {"description": "k, driving gain factor [N m per unit torque input] (paper: 90)"},
    "wheel_friction": {"description": "c, viscous friction factor of a wheel [kg m^2/s] (paper: 0.0479)"},
    "footprint_radius": {"description": "radius of the circular collision footprint [m] (default 0.25)"},
}
for _prop in ROBOT_PROPERTIES.values():
    _prop.update({"type": "number", "exclusiveMinimum": 0})

REGION_KINDS = ("obstacle", "slippery", "danger")

_CIRCLE = {
    "type": "object",
    "additionalProperties": False,
    "required": ["center", "radius"],
    "properties": {"center": _POINT, "radius": {"type": "number", "exclusiveMinimum": 0}},
}
_AREA = {
    "circle": _CIRCLE,
    "polygon": {"type": "array", "items": _POINT, "minItems": 3, "maxItems": 256, "description": "simple polygon [m]"},
}

TASKS: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "required": ["starts", "targets"],
    "description": "many tasks in one world: starts drawn from areas, targets from a list; some of each held out for "
    "evaluation only (docs/tasks.md). The world's own start and target stay its default task",
    "properties": {
        "seed": {"type": "integer", "minimum": 0, "description": "draws the targets of target areas (default 0)"},
        "starts": {
            "type": "array",
            "minItems": 1,
            "maxItems": 32,
            "description": "start areas (at most 32): a start is drawn uniformly among the places in one where the footprint fits",
            "items": {
                "type": "object",
                "additionalProperties": False,
                "required": ["name"],
                "oneOf": [{"required": ["polygon"]}, {"required": ["circle"]}],
                "properties": {
                    "name": {"type": "string", "description": "unique among the start areas"},
                    **_AREA,
                    "heading_deg": {
                        "type": "array", "items": _NUMBER, "minItems": 2, "maxItems": 2,
                        "description": "[low, high]: the heading is drawn uniformly in this range (default [-180, 180])",
                    },
                    "held_out": {"type": "boolean", "description": "evaluation only (default false)"},
                },
            },
        },
        "targets": {
            "type": "array",
            "minItems": 1,
            "maxItems": 64,
            "description": "targets: points, or areas drawn to `count` points with `seed`; at most 64 in all "
            "(pmrobot.world.worldfile.MAX_TASK_TARGETS), each costs one solve of the cost-to-go fields",
            "items": {
                "type": "object",
                "additionalProperties": False,
                "oneOf": [{"required": ["position"]}, {"required": ["polygon"]}, {"required": ["circle"]}],
                "properties": {
                    "position": _POINT,
                    **_AREA,
                    "count": {"type": "integer", "minimum": 1, "maximum": 64, "description": "areas only: targets drawn in it (default 1)"},
                    "held_out": {"type": "boolean", "description": "evaluation only (default false)"},
                },
            },
        },
    },
}

SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "pmrobot world",
    "description": "A 2-D world for the pmrobot differential-drive robot. Units: metres, degrees.",
    "type": "object",
    "additionalProperties": False,
    "required": ["name", "bounds", "start", "target"],
    "properties": {
        "name": {"type": "string", "pattern": "^[a-z0-9_-]+$", "description": "identifier of the world"},
        "description": {"type": "string", "description": "free text"},
        "bounds": {
            "type": "array",
            "items": _POINT,
            "minItems": 2,
            "maxItems": 2,
            "description": "[[xmin, ymin], [xmax, ymax]]; the edges are solid walls",
        },
        "start": {
            "type": "object",
            "additionalProperties": False,
            "required": ["position"],
            "properties": {
                "position": _POINT,
                "heading_deg": {"type": "number", "description": "initial heading, degrees CCW from +x (default 0)"},
            },
        },
        "target": {
            "type": "object",
            "additionalProperties": False,
            "required": ["position"],
            "properties": {
                "position": _POINT,
                "radius": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "description": "the target is reached within this distance [m] (default 0.3)",
                },
            },
        },
        "robot": {
            "type": "object",
            "additionalProperties": False,
            "description": "overrides of the paper's robot parameters",
            "properties": ROBOT_PROPERTIES,
        },
        "tasks": TASKS,
        "regions": {
            "type": "array",
            "maxItems": 200,
            "description": "at most 200 regions (pmrobot.world.worldfile.MAX_REGIONS)",
            "items": {
                "type": "object",
                "additionalProperties": False,
                "required": ["name", "kind"],
                "oneOf": [{"required": ["polygon"]}, {"required": ["circle"]}],
                "properties": {
                    "name": {"type": "string", "description": "unique within the world"},
                    "kind": {
                        "enum": list(REGION_KINDS),
                        "description": "obstacle: solid; slippery: torque x 0.8; danger: torque x 0.2",
                    },
                    "polygon": {
                        "type": "array",
                        "items": _POINT,
                        "minItems": 3,
                        "maxItems": 20000,
                        "description": "simple polygon, either winding, concave allowed; more than 256 vertices are simplified "
                        "within 1 mm (Ramer-Douglas-Peucker), and at most 2,000 may remain",
                    },
                    "circle": _CIRCLE,
                    "torque_scale": {
                        "type": "number",
                        "exclusiveMinimum": 0,
                        "maximum": 1,
                        "description": "fraction of the wheel torque that reaches the ground "
                        "(defaults: slippery 0.8, danger 0.2; not for obstacles)",
                    },
                },
            },
        },
    },
}


def world_schema() -> dict[str, Any]:
    """A copy of the JSON Schema, safe to modify."""
    return copy.deepcopy(SCHEMA)


def keys_of(*path: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(allowed keys, required keys) of the object at `path` (e.g. "regions", "circle")."""
    node = SCHEMA
    for step in path:
        node = node["properties"][step]
        if node.get("type") == "array":
            node = node["items"]
    return tuple(node["properties"]), tuple(node.get("required", ()))
