"""Cost-to-go fields: for every point of a world, what the rest of the way to the target costs.

Three fields, each solved once per world by fast marching (scikit-fmm's `travel_time`) on a grid of
nodes over the bounds, and cached (`cost_fields`):

- `distance`: the geodesic distance to the target [m] around obstacles and walls; the navigation
  controller steers down its gradient.
- `terrain`: each metre costs 1/torque_scale (1 on plain ground, 1.25 on slippery, 5 in danger;
  each node takes the mean over four points of its cell, so a boundary through a node counts half;
  or, with `terrain_at: wheels`, the price where the wheels are, see `FieldSettings.terrain_at`;
  `danger_margin_m` widens danger regions for this price):
  torque-seconds, or time at a given torque, in metres of plain-ground driving. The energy and hasty
  objectives' cost-to-go; its value at the start over the cruising speed sets the time limit.
- `safe`: the terrain cost plus the danger exposure, `safe_danger_cost * e^(-d / length)` per
  metre, `d` the distance to the nearest danger region (0 inside); the safe objective's cost-to-go.

A node is free when the robot's footprint, inflated by `margin_m`, clears every obstacle and wall;
the fields are solved over free nodes only, so routes respect the footprint. Nodes that are not free
(or that no route reaches) take the value of the nearest reached node plus the distance to it, so
that the field is defined everywhere the robot's centre can be and its gradient leads back out.
If the start cannot reach the target with the margin, the margin is dropped; if it still cannot,
`NoRoute` says so.

Reading a field during a step (`CostFields.sample`) is a bilinear interpolation of the node values:
the value and its gradient from the four nodes around the point.
"""

from __future__ import annotations

import collections
import math
from dataclasses import dataclass

import numpy as np

from pmrobot.files.yamlread import FileProblems, Problem
from pmrobot.world.worldfile import World

FIELD_NAMES = ("distance", "terrain", "safe")
TERRAIN_AT = ("centre", "wheels")
OBJECTIVE_FIELDS = {"energy": "terrain", "hasty": "terrain", "safe": "safe"}
"""the field each objective's shaping uses"""


class NoRoute(FileProblems):
    """The robot's footprint cannot get from the start to the target; `problems` holds the one reason."""

    def __init__(self, world: World):
        footprint = world.robot.footprint_radius
        message = (
            f"no route from the start {list(world.start_position)} to the target {list(world.target_position)} "
            f"for the robot's footprint (radius {footprint:g} m): obstacles or walls close every way"
        )
        super().__init__([Problem(world.source, 1, 1, "regions", message)])


class FieldsTooLarge(FileProblems):
    """A world too large for its fields' grid; `problems` holds the one reason, at the world's bounds."""

    def __init__(self, world: World, message: str):
        line, column = world.line_of("bounds")
        super().__init__([Problem(world.source, line, column, "bounds", message)])


@dataclass(frozen=True)
class FieldSettings:
    resolution_m: float = 0.05
    """node spacing [m]"""
    margin_m: float = 0.1
    """the footprint is inflated by this much against obstacles and walls [m]"""
    danger_cost: float = 5.0
    """safe: exposure per metre at the danger boundary and inside"""
    danger_length_m: float = 1.0
    """safe: the exposure decays as e^(-d / danger_length_m) outside"""
    terrain_at: str = "centre"
    """where a node's terrain is read: 'centre' (the node's cell) or 'wheels': the wheels, half a
    track from the centre on either side, for the worst heading, as 2 / (scale_right + scale_left)
    (the speed of a differential drive follows the mean of its wheels' torque scales). Along a
    boundary with one wheel over danger that is 1.67 per metre, not 1: routes keep their wheels off
    costly ground unless crossing it pays"""
    danger_margin_m: float = 0.0
    """a point within this distance of a danger region pays danger's price [m]: the robot does not
    follow its route exactly (it swings wide on bends), and where a route grazes danger a few
    centimetres of error cost five times the ground's price; 0 reads the regions as drawn"""


def grid_counts(width: float, height: float, resolution: float) -> tuple[int, int]:
    """(nx, ny): the nodes along x and y of a field grid over a width x height world at this spacing."""
    return max(1, int(round(width / resolution))) + 1, max(1, int(round(height / resolution))) + 1


def grid_points(world: World, spacing: float, max_nodes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A grid of nodes over the world's bounds, `spacing` apart or coarser to stay within `max_nodes`:
    (xs (nx,), ys (ny,), points (ny * nx, 2), row by row)."""
    (x0, y0), (x1, y1) = world.bounds
    spacing = max(spacing, math.sqrt((x1 - x0) * (y1 - y0) / max_nodes))
    nx, ny = grid_counts(x1 - x0, y1 - y0, spacing)
    xs, ys = np.linspace(x0, x1, nx), np.linspace(y0, y1, ny)
    gx, gy = np.meshgrid(xs, ys)
    return xs, ys, np.column_stack([gx.ravel(), gy.ravel()])


class CostFields:
    """The three fields of one world on one grid of nodes; `values[name]` is (ny, nx), row j at
    y = y0 + j*hy, column i at x = x0 + i*hx."""

    def __init__(self, world: World, settings: FieldSettings):
        self.settings = settings
        (x0, y0), (x1, y1) = world.bounds
        self.nx, self.ny = grid_counts(x1 - x0, y1 - y0, settings.resolution_m)
        self.x0, self.y0 = x0, y0
        self.hx, self.hy = (x1 - x0) / (self.nx - 1), (y1 - y0) / (self.ny - 1)
        xs, ys = x0 + self.hx * np.arange(self.nx), y0 + self.hy * np.arange(self.ny)
        gx, gy = np.meshgrid(xs, ys)
        points = np.column_stack([gx.ravel(), gy.ravel()])
        shape = (self.ny, self.nx)
        clearance = clearance_of(world, points).reshape(shape)
        slowness = self._slowness(world, points).reshape(shape)
        danger = danger_distance_of(world, points).reshape(shape)
        # A target disc narrower than the grid is read one node spacing wide, so that some node is in it.
        target_phi = np.hypot(gx - world.target_position[0], gy - world.target_position[1]) - max(world.target_radius, max(self.hx, self.hy))
        exposure = settings.danger_cost * np.exp(-danger / settings.danger_length_m)
        costs = {"distance": np.ones(shape), "terrain": slowness, "safe": slowness + exposure}
        footprint = world.robot.footprint_radius
        for margin in (settings.margin_m, 0.0):
            free = (clearance >= footprint + margin) | ((target_phi <= 0) & (clearance >= footprint))
            reached = self._solve(target_phi, costs["distance"], free)
            if self._connected(world, reached, margin):
                break
        else:
            raise NoRoute(world)
        self.margin_m, self.free = margin, free
        self.values = {name: self._filled(self._solve(target_phi, cost, free)) for name, cost in costs.items()}
        self._flat = {name: v.ravel().tolist() for name, v in self.values.items()}
        self._last: dict[str, tuple] = {}
        self._cell: tuple | None = None  # the last sampled point, its cell's first node and weights
        self._fx_max, self._fy_max = self.nx - 1.000001, self.ny - 1.000001

    def _slowness(self, world: World, points: np.ndarray) -> np.ndarray:
        """Each node's terrain price per metre (see FieldSettings.terrain_at)."""
        if self.settings.terrain_at == "wheels":
            track = world.robot.half_track
            axes = [(math.cos(a) * track, math.sin(a) * track) for a in np.arange(4) * math.pi / 4]
            margin = self.settings.danger_margin_m
            pairs = [2.0 / (terrain_scale_of(world, points + axis, margin) + terrain_scale_of(world, points - np.asarray(axis), margin)) for axis in axes]
            return np.max(pairs, axis=0)
        quarter = np.array([[-1, -1], [1, -1], [-1, 1], [1, 1]]) * (self.hx / 4, self.hy / 4)
        return np.mean([1.0 / terrain_scale_of(world, points + offset, self.settings.danger_margin_m) for offset in quarter], axis=0)

    def _solve(self, phi: np.ndarray, cost: np.ndarray, free: np.ndarray) -> np.ma.MaskedArray:
        import skfmm

        masked = np.ma.MaskedArray(phi, mask=~free)
        t = skfmm.travel_time(masked, 1.0 / cost, dx=(self.hy, self.hx))
        t = np.ma.MaskedArray(t) if not isinstance(t, np.ma.MaskedArray) else t
        return np.ma.where(phi <= 0, 0.0, np.ma.maximum(t, 0.0))

    def _connected(self, world: World, reached: np.ma.MaskedArray, margin: float) -> bool:
        """Whether a reached node lies within the inflation (plus two nodes) of the start."""
        sx, sy = world.start_position
        r = margin + 2 * max(self.hx, self.hy)
        i0, i1 = self._index_range(sx, r, self.x0, self.hx, self.nx)
        j0, j1 = self._index_range(sy, r, self.y0, self.hy, self.ny)
        mask = np.ma.getmaskarray(reached)[j0:j1, i0:i1]
        return bool((~mask).any())

    @staticmethod
    def _index_range(c: float, r: float, origin: float, h: float, n: int) -> tuple[int, int]:
        return max(0, int(math.floor((c - r - origin) / h))), min(n, int(math.ceil((c + r - origin) / h)) + 1)

    def _filled(self, t: np.ma.MaskedArray) -> np.ndarray:
        """Unreached nodes: the nearest reached node's value plus the distance to it."""
        from scipy.ndimage import distance_transform_edt

        missing = np.ma.getmaskarray(t)
        values = np.ma.getdata(t).astype(float)
        if missing.any():
            distance, (jj, ii) = distance_transform_edt(missing, sampling=(self.hy, self.hx), return_indices=True)
            values = values[jj, ii] + distance
        return values

    def sample(self, name: str, point: tuple[float, float]) -> tuple[float, float, float]:
        """(value, d/dx, d/dy) of field `name` at `point`, bilinear between the four nodes around it
        (points outside the bounds read the nearest edge). The last sample of each field is kept, and
        the last point's cell and weights: in a step the controller, the rewards and the observation
        all read the same point, of several fields."""
        last = self._last.get(name)
        if last is not None and last[0] == point:
            return last[1]
        cell = self._cell
        if cell is None or cell[0] != point:
            fx = (point[0] - self.x0) / self.hx  # clamped as min(max(f, 0.0), n - 1.000001) would
            if fx < 0.0:
                fx = 0.0
            elif fx > self._fx_max:
                fx = self._fx_max
            fy = (point[1] - self.y0) / self.hy
            if fy < 0.0:
                fy = 0.0
            elif fy > self._fy_max:
                fy = self._fy_max
            i, j = int(fx), int(fy)
            self._cell = cell = (point, j * self.nx + i, fx - i, fy - j)
        _, k, ax, ay = cell
        flat, nx = self._flat[name], self.nx
        v00, v10, v01, v11 = flat[k], flat[k + 1], flat[k + nx], flat[k + nx + 1]
        bottom, top = v00 + ax * (v10 - v00), v01 + ax * (v11 - v01)
        dx = ((1 - ay) * (v10 - v00) + ay * (v11 - v01)) / self.hx
        result = (bottom + ay * (top - bottom), dx, (top - bottom) / self.hy)
        self._last[name] = (point, result)
        return result

    def value(self, name: str, point: tuple[float, float]) -> float:
        return self.sample(name, point)[0]

    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """The nodes' x (nx,) and y (ny,) coordinates."""
        return self.x0 + self.hx * np.arange(self.nx), self.y0 + self.hy * np.arange(self.ny)

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        del state["_flat"], state["_last"], state["_cell"]  # rebuilt from the arrays: a pickled environment stays small
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._flat = {name: v.ravel().tolist() for name, v in self.values.items()}
        self._last, self._cell = {}, None


def _chunks(points: np.ndarray, size: int = 20_000):
    for start in range(0, len(points), size):
        yield points[start : start + size]


def _region_distances(region, points: np.ndarray) -> np.ndarray:
    return np.concatenate([region.distances(chunk) for chunk in _chunks(points)]) if len(points) else np.zeros(0)


def clearance_of(world: World, points: np.ndarray) -> np.ndarray:
    """Distance from each of (N, 2) points to the nearest obstacle or wall [m] (0 inside an obstacle)."""
    (x0, y0), (x1, y1) = world.bounds
    px, py = points[:, 0], points[:, 1]
    walls = np.minimum.reduce([px - x0, x1 - px, py - y0, y1 - py])
    out = walls
    for region in world.of_kind("obstacle"):
        out = np.minimum(out, _region_distances(region, points))
    return out


def terrain_scale_of(world: World, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """The lowest torque scale of the regions covering each point, danger regions read `margin` wider;
    1 on plain ground."""
    scale = np.ones(len(points))
    for region in world.regions:
        if region.kind != "obstacle":
            inside = _region_distances(region, points) <= (margin if region.kind == "danger" else 0.0)
            scale[inside] = np.minimum(scale[inside], region.torque_scale)
    return scale


def danger_distance_of(world: World, points: np.ndarray) -> np.ndarray:
    """Distance from each of (N, 2) points to the nearest danger region [m] (0 inside; inf without danger)."""
    danger = world.of_kind("danger")
    if not danger:
        return np.full(len(points), np.inf)
    return np.min([_region_distances(region, points) for region in danger], axis=0)


FIELD_BYTES_PER_NODE = 450
"""what one node of the three fields keeps in memory (the arrays and the lists `sample` reads),
measured with tracemalloc on the paper world: 440 bytes, 540 at the peak of a solve"""
FIELD_CACHE_BYTES = 4 * 2**30
"""the fields kept in memory at most, all worlds and targets together (`cost_fields`): the least
recently used are dropped beyond it"""

_CACHE: collections.OrderedDict = collections.OrderedDict()


def field_bytes(nodes: int) -> int:
    """What one world's (one target's) fields of this many nodes keep in memory."""
    return nodes * FIELD_BYTES_PER_NODE


def cost_fields(world: World, settings: FieldSettings = FieldSettings()) -> CostFields:
    """The fields of `world` (cached per world and settings: environments of one world, and the tasks of
    one target, share them), within FIELD_CACHE_BYTES."""
    key = (world, settings)
    found = _CACHE.get(key)
    if found is not None:
        _CACHE.move_to_end(key)
        return found
    found = _CACHE[key] = CostFields(world, settings)
    while len(_CACHE) > 1 and sum(field_bytes(f.nx * f.ny) for f in _CACHE.values()) > FIELD_CACHE_BYTES:
        _CACHE.popitem(last=False)
    return found
