"""World files: YAML in, frozen plain data out, and one readable message per problem.

A world is bounds (solid walls), a start pose, a target and a list of regions (obstacle, slippery,
danger), each a simple polygon or a circle. `load_world` returns a `World` or raises `WorldError`
holding every problem found, each with the file, line, column and key path. This module knows
nothing of pymunk or torch: it is the data the simulation is built from.
"""

from __future__ import annotations

import difflib
import functools
import math
import re
from dataclasses import dataclass, field, fields
from pathlib import Path

import yaml

from pmrobot.files.yamlread import FileProblems, Invalid, NodeReader, Problem, read_text
from pmrobot.world import geometry
from pmrobot.world.region import Point, Region
from pmrobot.world.schema import REGION_KINDS, keys_of
from pmrobot.world.taskfile import Tasks, read_tasks

DEFAULT_TORQUE_SCALE = {"obstacle": 1.0, "slippery": 0.8, "danger": 0.2}
DEFAULT_TARGET_RADIUS = 0.3
_NAME_RE = re.compile(r"^[a-z0-9_-]+$")

# What a world may hold, checked before the work grows with it (docs/worlds.md, "Limits"). Measured on
# the 2-core machine: a world file is composed at about 1 s per 200 kB of YAML; a polygon's checks
# cost about 0.1 s per thousand vertices; every field node pays for every polygon edge.
MAX_FILE_BYTES = 256 * 1024
"""a world file's size: a world of a few regions is a few kB"""
MAX_REGIONS = 200
"""regions in one world"""
MAX_POLYGON_VERTICES_READ = 20_000
"""vertices a polygon may list (before simplification)"""
SIMPLIFY_ABOVE_VERTICES = 256
"""a polygon of more vertices is simplified (Ramer-Douglas-Peucker) within SIMPLIFY_TOLERANCE_M"""
SIMPLIFY_TOLERANCE_M = 0.001
"""no dropped vertex lies farther than this from the kept outline [m]: far below the fields' 5 cm
grid and the robot's footprint"""
MAX_POLYGON_VERTICES = 2_000
"""vertices a polygon may keep after simplification"""


@dataclass(frozen=True)
class RobotParams:
    """The paper's robot (§2). Every field can be overridden in a world's `robot:` mapping."""

    mass: float = 25.5
    """M [kg]"""
    inertia: float = 0.6541
    """Iv, about the centre of gravity [kg m^2]"""
    half_track: float = 0.165
    """l, centre to each wheel [m]"""
    wheel_radius: float = 0.05
    """r [m]"""
    wheel_inertia: float = 0.4419e-3
    """Iw, one wheel [kg m^2]"""
    drive_gain: float = 90.0
    """k, ground force per unit torque input is k/r"""
    wheel_friction: float = 0.0479
    """c, viscous friction of a wheel [kg m^2/s]"""
    footprint_radius: float = 0.25
    """radius of the circular collision footprint [m]; not in the paper"""


@dataclass(frozen=True)
class World:
    name: str
    bounds: tuple[Point, Point]
    """((xmin, ymin), (xmax, ymax)) [m]"""
    start_position: Point
    start_heading_deg: float
    target_position: Point
    target_radius: float
    robot: RobotParams = field(default_factory=RobotParams)
    regions: tuple[Region, ...] = ()
    description: str = ""
    tasks: Tasks | None = None
    """many (start, target) tasks in this world (`pmrobot.world.taskfile`); None: the one task"""
    source: str = "<string>"
    """where the world was read from, for messages"""
    key_lines: tuple[tuple[str, int, int], ...] = field(default=(), compare=False, repr=False)
    """(top-level key, line, column) in the source, for messages about the world as a whole"""

    def line_of(self, key: str) -> tuple[int, int]:
        """The line and column of a top-level key in the source (1, 1 if unknown)."""
        return next(((line, column) for k, line, column in self.key_lines if k == key), (1, 1))

    def of_kind(self, kind: str) -> tuple[Region, ...]:
        return tuple(self.regions[i] for i in self.indices_of(kind))

    def indices_of(self, kind: str) -> tuple[int, ...]:
        """Positions in `regions` of the regions of `kind` (cached: the sensors ask every step)."""
        return self._indices_by_kind.get(kind, ())

    @functools.cached_property
    def _indices_by_kind(self) -> dict[str, tuple[int, ...]]:
        out: dict[str, list[int]] = {}
        for i, region in enumerate(self.regions):
            out.setdefault(region.kind, []).append(i)
        return {kind: tuple(indices) for kind, indices in out.items()}

    @property
    def size(self) -> tuple[float, float]:
        (x0, y0), (x1, y1) = self.bounds
        return x1 - x0, y1 - y0


class WorldError(FileProblems):
    """A world file could not be loaded; `problems` lists every reason."""


def shipped_worlds() -> dict[str, Path]:
    """The worlds installed with the package (`pmrobot.worlds`), by name: {"paper": path, ...}."""
    from importlib.resources import files

    folder = files("pmrobot.worlds")
    return {Path(f.name).stem: Path(str(f)) for f in sorted(folder.iterdir(), key=lambda f: f.name) if f.name.endswith(".yaml")}


def world_path(spec: str | Path) -> Path:
    """The file a world argument names: a path to a file if one exists there; otherwise a shipped
    world's name ("paper", "paper.yaml"). Neither: WorldError, naming the shipped worlds."""
    path = Path(spec)
    if path.exists() or len(path.parts) > 1:
        return path
    shipped = shipped_worlds()
    name = path.stem if path.suffix in (".yaml", ".yml") else path.name
    if name in shipped:
        return shipped[name]
    guess = difflib.get_close_matches(name, shipped, n=1)
    hint = f"did you mean '{guess[0]}'? " if guess else ""
    raise WorldError(
        [Problem(str(spec), 1, 1, "", f"no such file, and no shipped world of that name ({hint}shipped: {', '.join(shipped)})")]
    )


def load_world(path: str | Path) -> World:
    """Read and validate a world file, given as a path or as a shipped world's name (`shipped_worlds`)."""
    path = world_path(path)
    return load_world_text(read_text(path, WorldError), str(path))


def load_world_text(text: str, filename: str = "<string>") -> World:
    """Validate a world given as YAML text; `filename` appears in messages."""
    return _Loader(filename).load(text)


class _Loader(NodeReader):
    """The world's structure on top of the generic typed readers."""

    def mapping(self, node: yaml.Node, path: str, *schema_path: str) -> dict[str, yaml.Node]:
        allowed, required = keys_of(*schema_path)
        return self.keys(node, path, allowed, required)

    # -- the document -------------------------------------------------------------------------

    def load(self, text: str) -> World:
        if len(text) > MAX_FILE_BYTES:
            lines = text.splitlines() or [""]
            longest = max(range(len(lines)), key=lambda i: len(lines[i]))
            raise WorldError([Problem(
                self.filename, longest + 1, 1, "",
                f"the file is {len(text):,} bytes (limit {MAX_FILE_BYTES:,}); a world of a few regions is a few kB. Its longest "
                f"line ({len(lines[longest]):,} characters) is the likely cause, as a polygon exported point by point: simplify it "
                f"to a few hundred vertices (pmrobot keeps polygons within {SIMPLIFY_TOLERANCE_M * 1000:g} mm of what you draw)",
            )])
        root = self.compose(text, "the file is empty; a world needs name, bounds, start and target")
        if root is None:
            raise WorldError(self.problems)
        try:
            world = self.world(root)
        except Invalid:
            world = None
        if self.problems or world is None:
            if not self.problems:  # pragma: no cover - every Invalid reports first
                self.report(root, "", "invalid world")
            raise WorldError(sorted(self.problems, key=lambda p: (p.line, p.column)))
        return world

    def world(self, root: yaml.Node) -> World:
        top = self.mapping(root, "")
        name = self.optional(self.text, top, "name", "")
        if name is not None and not _NAME_RE.match(name):
            self.report(top["name"], "name", f"'{name}' must be lower-case letters, digits, '_' or '-'")
        description = self.optional(self.text, top, "description", "", "")
        bounds = self.optional(self.bounds, top, "bounds", "")
        robot = self.optional(self.robot, top, "robot", "", RobotParams())
        start = self.optional(self.pose, top, "start", "")
        target = self.optional(self.target, top, "target", "")
        regions = self.optional(self.regions, top, "regions", "", [])
        if bounds is not None:
            self.check_placement(top, bounds, robot, start, target, regions)
        tasks = None
        if "tasks" in top and bounds is not None:
            try:
                tasks = read_tasks(self, top["tasks"], "tasks", bounds, robot, regions)
            except Invalid:
                pass
        if self.problems or None in (name, bounds, start, target):
            raise Invalid()
        return World(
            name=name,
            description=description,
            bounds=bounds,
            start_position=start[0],
            start_heading_deg=start[1],
            target_position=target[0],
            target_radius=target[1],
            robot=robot,
            regions=tuple(region for region, _, _ in regions),
            tasks=tasks,
            source=self.filename,
            key_lines=tuple((key, node.start_mark.line + 1, node.start_mark.column + 1) for key, node in top.items()),
        )

    def bounds(self, node: yaml.Node, path: str) -> tuple[Point, Point]:
        items = self.sequence(node, path)
        if len(items) != 2:
            raise self.fail(node, path, f"expected [[xmin, ymin], [xmax, ymax]], got a list of {len(items)}")
        lo, hi = self.point(items[0], f"{path}[0]"), self.point(items[1], f"{path}[1]")
        if not (lo[0] < hi[0] and lo[1] < hi[1]):
            raise self.fail(node, path, f"the max corner {list(hi)} must be above and right of the min corner {list(lo)}")
        return lo, hi

    def robot(self, node: yaml.Node, path: str) -> RobotParams:
        given = self.mapping(node, path, "robot")
        values = {}
        for f in fields(RobotParams):
            value = self.optional(self.positive, given, f.name, path)
            if value is not None:
                values[f.name] = value
        return RobotParams(**values)

    def pose(self, node: yaml.Node, path: str) -> tuple[Point, float]:
        m = self.mapping(node, path, "start")
        position = self.optional(self.point, m, "position", path)
        heading = self.optional(self.number, m, "heading_deg", path, 0.0)
        if position is None:
            raise Invalid()
        return position, heading

    def target(self, node: yaml.Node, path: str) -> tuple[Point, float]:
        m = self.mapping(node, path, "target")
        position = self.optional(self.point, m, "position", path)
        radius = self.optional(self.positive, m, "radius", path, DEFAULT_TARGET_RADIUS)
        if position is None:
            raise Invalid()
        return position, radius

    def regions(self, node: yaml.Node, path: str) -> list[tuple[Region, yaml.Node, str]]:
        out = []
        first_seen: dict[str, int] = {}
        items = self.sequence(node, path)
        if len(items) > MAX_REGIONS:
            raise self.fail(node, path, f"{len(items)} regions (limit {MAX_REGIONS}): merge neighbouring regions of one kind")
        for i, item in enumerate(items):
            sub = f"{path}[{i}]"
            try:
                region, name_node = self.region(item, sub)
            except Invalid:
                continue
            if region.name in first_seen:
                self.report(
                    name_node, f"{sub}.name", f"duplicate region name '{region.name}' (first at line {first_seen[region.name]})"
                )
            else:
                first_seen[region.name] = name_node.start_mark.line + 1
            out.append((region, item, sub))
        return out

    def region(self, node: yaml.Node, path: str) -> tuple[Region, yaml.Node]:
        """The region and the node of its name (for duplicate-name messages)."""
        m = self.mapping(node, path, "regions")
        name = self.optional(self.text, m, "name", path)
        kind = self.optional(self.text, m, "kind", path)
        if kind is not None and kind not in REGION_KINDS:
            guess = difflib.get_close_matches(kind, REGION_KINDS, n=1)
            hint = f"; did you mean '{guess[0]}'?" if guess else ""
            self.report(m["kind"], f"{path}.kind", f"'{kind}' is not one of {', '.join(REGION_KINDS)}{hint}")
            kind = None
        has_polygon, has_circle = "polygon" in m, "circle" in m
        if has_polygon and has_circle:
            self.report(m["circle"], f"{path}.circle", "a region has a polygon or a circle, not both")
        elif not (has_polygon or has_circle):
            self.report(node, path, "a region needs a 'polygon' or a 'circle'")
        polygon = self.optional(self.polygon, m, "polygon", path) if has_polygon and not has_circle else None
        circle = self.optional(self.circle, m, "circle", path) if has_circle and not has_polygon else None
        scale = self.optional(self.number, m, "torque_scale", path)
        if scale is not None:
            if kind == "obstacle":
                self.report(
                    m["torque_scale"],
                    f"{path}.torque_scale",
                    "obstacles are solid; torque_scale is for slippery and danger regions",
                )
            elif not 0 < scale <= 1:
                self.report(m["torque_scale"], f"{path}.torque_scale", f"must be in (0, 1], got {m['torque_scale'].value}")
        if None in (name, kind) or (polygon is None and circle is None):
            raise Invalid()
        if scale is None or kind == "obstacle" or not 0 < scale <= 1:
            scale = DEFAULT_TORQUE_SCALE[kind]
        return Region(name=name, kind=kind, torque_scale=scale, polygon=polygon, circle=circle), m["name"]

    def polygon(self, node: yaml.Node, path: str) -> tuple[Point, ...]:
        items = self.sequence(node, path)
        if len(items) > MAX_POLYGON_VERTICES_READ:
            raise self.fail(node, path, f"{len(items):,} vertices (limit {MAX_POLYGON_VERTICES_READ:,}): simplify the polygon before export")
        points = self.each(self.point, items, path)
        if len(points) < 3:
            raise self.fail(node, path, f"a polygon needs at least 3 vertices, got {len(points)}")
        for i in range(len(points)):
            if points[i] == points[i - 1]:
                raise self.fail(items[i], f"{path}[{i}]", f"vertex {list(points[i])} repeats the vertex before it")
        # In this order, so that the message names the real cause: a bow-tie's signed area can cancel to
        # zero, and collinear vertices make every edge overlap the closing one.
        area = geometry.signed_area(points)
        extent = max(max(abs(x), abs(y)) for x, y in points)
        if geometry.collinear(points):
            raise self.fail(node, path, "the polygon has zero area (its vertices are collinear)")
        crossing = geometry.self_intersection(points)
        if crossing is not None:
            i, j = crossing
            n = len(points)
            raise self.fail(
                node,
                path,
                f"the polygon intersects itself: edge {list(points[i])}->{list(points[(i + 1) % n])} "
                f"meets edge {list(points[j])}->{list(points[(j + 1) % n])}",
            )
        if abs(area) <= 1e-12 * max(extent, 1.0) ** 2:
            raise self.fail(node, path, "the polygon has zero area")
        if len(points) > SIMPLIFY_ABOVE_VERTICES:
            points = geometry.simplify_closed(points, SIMPLIFY_TOLERANCE_M)
            if len(points) > MAX_POLYGON_VERTICES:
                raise self.fail(
                    node, path, f"{len(items):,} vertices, {len(points):,} after simplifying within {SIMPLIFY_TOLERANCE_M * 1000:g} mm "
                    f"(limit {MAX_POLYGON_VERTICES:,}): split the region, or simplify it coarser before export",
                )
            area = geometry.signed_area(points)
        return tuple(points) if area > 0 else tuple(reversed(points))

    def circle(self, node: yaml.Node, path: str) -> tuple[Point, float]:
        m = self.mapping(node, path, "regions", "circle")
        center = self.optional(self.point, m, "center", path)
        radius = self.optional(self.positive, m, "radius", path)
        if center is None or radius is None:
            raise Invalid()
        return center, radius

    # -- cross-field checks -------------------------------------------------------------------

    def check_placement(self, top, bounds, robot, start, target, regions) -> None:
        (x0, y0), (x1, y1) = bounds

        def inside(p: Point, margin: float = 0.0) -> bool:
            return x0 + margin <= p[0] <= x1 - margin and y0 + margin <= p[1] <= y1 - margin

        for region, node, path in regions:
            if region.polygon is not None:
                outside = [p for p in region.polygon if not inside(p)]
                if outside:
                    self.report(node, path, f"region '{region.name}' has vertex {list(outside[0])} outside the bounds")
            else:
                (cx, cy), radius = region.circle
                if not (x0 <= cx - radius and cx + radius <= x1 and y0 <= cy - radius and cy + radius <= y1):
                    self.report(node, path, f"circle '{region.name}' reaches outside the bounds")
        obstacles = [r for r, _, _ in regions if r.kind == "obstacle"]
        footprint = robot.footprint_radius
        if start is not None:
            node = top["start"]
            if not inside(start[0], footprint):
                self.report(
                    node,
                    "start.position",
                    f"the robot (footprint radius {footprint} m) at {list(start[0])} does not fit inside the bounds",
                )
            for obstacle in obstacles:
                if obstacle.distance(start[0]) < footprint:
                    self.report(
                        node,
                        "start.position",
                        f"the robot (footprint radius {footprint} m) at {list(start[0])} overlaps obstacle '{obstacle.name}'",
                    )
        if target is not None:
            node = top["target"]
            if not inside(target[0]):
                self.report(node, "target.position", f"{list(target[0])} is outside the bounds")
            for obstacle in obstacles:
                if obstacle.contains(target[0]):
                    self.report(node, "target.position", f"{list(target[0])} is inside obstacle '{obstacle.name}'")
        if start is not None and target is not None:
            if math.dist(start[0], target[0]) <= target[1]:
                self.report(top["start"], "start.position", "the start is already inside the target")
