"""World files -> `World`: frozen dataclasses of bounds, regions, start and target (`worldfile`),
the polygon geometry they are checked with (`geometry`), and the JSON Schema (`schema`).
Plain data: nothing here knows pymunk, Gymnasium or torch."""

from pmrobot.world.worldfile import (
    Problem,
    Region,
    RobotParams,
    World,
    WorldError,
    load_world,
    load_world_text,
    shipped_worlds,
    world_path,
)

__all__ = ["Problem", "Region", "RobotParams", "World", "WorldError", "load_world", "load_world_text", "shipped_worlds", "world_path"]
