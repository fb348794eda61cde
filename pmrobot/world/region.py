"""A named area of a world: an obstacle, slippery ground, danger, or a task's start or target area.

The one shape both world files (`worldfile`) and their tasks sections (`taskfile`) are read into: a
simple polygon or a circle, with the distances and containment the fields, sensors and checks ask of it.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from pmrobot.world import geometry

Point = tuple[float, float]


@dataclass(frozen=True)
class Region:
    """A named area of one kind. Exactly one of `polygon` (counter-clockwise) and `circle` is set."""

    name: str
    kind: str
    torque_scale: float
    """fraction of the commanded torque that reaches the ground here (1.0 for obstacles)"""
    polygon: tuple[Point, ...] | None = None
    circle: tuple[Point, float] | None = None
    """(centre, radius)"""

    def distance(self, p: Point) -> float:
        """Distance from p to the region: 0 inside, else to its boundary [m]."""
        if self.circle is not None:
            (cx, cy), radius = self.circle
            return max(0.0, math.hypot(p[0] - cx, p[1] - cy) - radius)
        return geometry.distance_to_polygon(p, self.polygon)

    def distances(self, points):
        """`distance` for an (N, 2) array of points: an (N,) array."""
        import numpy as np

        points = np.asarray(points, dtype=float)
        if self.circle is not None:
            (cx, cy), radius = self.circle
            return np.maximum(0.0, np.hypot(points[:, 0] - cx, points[:, 1] - cy) - radius)
        return self._polygon_distances(points)

    def signed_distance(self, point: tuple[float, float]) -> float:
        """`signed_distances` for one point, the same bits (plain floats for a polygon)."""
        if self.circle is not None:
            return float(self.signed_distances([point])[0])
        return self._polygon_distances.signed_one(float(point[0]), float(point[1]))

    def signed_distances(self, points):
        """Distances from an (N, 2) array of points to the region's boundary, negative inside: (N,)."""
        import numpy as np

        points = np.asarray(points, dtype=float)
        if self.circle is not None:
            (cx, cy), radius = self.circle
            return np.hypot(points[:, 0] - cx, points[:, 1] - cy) - radius
        return self._polygon_distances.signed(points)

    @functools.cached_property
    def _polygon_distances(self) -> geometry.PolygonDistances:
        return geometry.PolygonDistances(self.polygon)

    def contains(self, p: Point) -> bool:
        return self.distance(p) == 0.0

    def length_inside(self, a: Point, b: Point) -> float:
        """Length of the segment a->b inside the region [m]."""
        if self.circle is not None:
            return geometry.length_inside_circle(a, b, *self.circle)
        return geometry.length_inside_polygon(a, b, self.polygon)


def placement_problem(bounds: tuple[Point, Point], obstacles, point: Point, clearance: float = 0.0) -> str | None:
    """What keeps the robot's centre off `point`, as the end of a sentence about it: outside the bounds
    (by `clearance`), or inside (within `clearance` of) an obstacle; None where it may stand."""
    (x0, y0), (x1, y1) = bounds
    if not (x0 + clearance <= point[0] <= x1 - clearance and y0 + clearance <= point[1] <= y1 - clearance):
        return f"is outside the bounds {[list(c) for c in bounds]}" + (f" by the footprint radius {clearance:g} m" if clearance else "")
    for obstacle in obstacles:
        if obstacle.contains(point) or obstacle.distance(point) < clearance:
            return ("is inside" if obstacle.contains(point) or not clearance else f"is within the footprint radius {clearance:g} m of") + f" obstacle '{obstacle.name}'"
    return None
