"""The `tasks:` section of a world file: many (start, target) tasks in one world, some held out.

Start areas (polygons or circles, each with a heading range) and targets (points, or areas drawn to a
count of points with the section's seed, deterministically, when the file is read). Either kind may be
`held_out`: such a start area or target is used by evaluation only, never in training. This module
reads and checks what the file alone can tell (shapes, bounds, obstacles, counts, that both a training
part and a held-out part exist); where the footprint fits in a start area, and whether every target is
reachable from every start area, need the cost-to-go grid and are checked by `pmrobot.env.tasks`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import yaml

from pmrobot.files.yamlread import Invalid
from pmrobot.world.region import Point, Region, placement_problem
from pmrobot.world.schema import keys_of

MAX_START_AREAS = 32
"""start areas in one world"""
MAX_TASK_TARGETS = 64
"""targets in one world, listed and drawn together: each costs one solve of the cost-to-go fields
(about 1 s and 18 MB on a 10 m world at 5 cm) when first used"""
MAX_AREA_VERTICES = 256
"""vertices of a start or target area's polygon"""
DRAW_ATTEMPTS = 10_000
"""uniform draws in an area's bounding box before a target area is said to have no room"""


@dataclass(frozen=True)
class StartArea:
    name: str
    shape: object
    """a `pmrobot.world.region.Region` of kind 'area': its polygon or circle, with distances"""
    heading_deg: tuple[float, float] = (-180.0, 180.0)
    """[low, high]: the start heading is drawn uniformly in this range"""
    held_out: bool = False
    line: int = field(default=1, compare=False)
    column: int = field(default=1, compare=False)
    path: str = field(default="", compare=False)
    """its key path in the file, for messages: 'tasks.starts[1]'"""


@dataclass(frozen=True)
class TaskTarget:
    position: Point
    held_out: bool = False
    origin: str = ""
    """where it comes from: 'targets[2]' or 'targets[3], draw 1 of 4'"""
    line: int = field(default=1, compare=False)
    column: int = field(default=1, compare=False)


@dataclass(frozen=True)
class Tasks:
    starts: tuple[StartArea, ...]
    targets: tuple[TaskTarget, ...]
    seed: int = 0
    line: int = field(default=1, compare=False)
    column: int = field(default=1, compare=False)

    def training_starts(self) -> tuple[StartArea, ...]:
        return tuple(s for s in self.starts if not s.held_out)

    def training_targets(self) -> tuple[TaskTarget, ...]:
        return tuple(t for t in self.targets if not t.held_out)

    def held_out_combinations(self) -> tuple[tuple[StartArea, TaskTarget], ...]:
        """Every (start area, target) of which at least one is held out: the pairs training never saw."""
        return tuple((s, t) for t in self.targets for s in self.starts if s.held_out or t.held_out)


def _mark(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


def read_tasks(loader, node: yaml.Node, path: str, bounds, robot, regions) -> Tasks:
    """The tasks section, read with the world loader's typed readers (`loader`: `worldfile._Loader`);
    every problem is reported on it. `regions`: the world's (Region, node, path) list."""
    top = loader.keys(node, path, *keys_of("tasks"))
    seed = loader.optional(loader.integer, top, "seed", path, 0)
    if seed is not None and seed < 0:
        loader.report(top["seed"], f"{path}.seed", f"must be 0 or more, got {top['seed'].value}")
        seed = 0
    obstacles = [r for r, _, _ in regions if r.kind == "obstacle"]
    starts = loader.optional(lambda n, p: _starts(loader, n, p, bounds, robot), top, "starts", path, [])
    targets = loader.optional(lambda n, p: _targets(loader, n, p, bounds, robot, obstacles, seed or 0), top, "targets", path, [])
    line, column = _mark(node)
    if starts and targets:
        if not any(not s.held_out for s in starts) or not any(not t.held_out for t in targets):
            loader.report(node, path, "training needs at least one start area and one target that are not held_out")
        if not any(s.held_out for s in starts) and not any(t.held_out for t in targets):
            loader.report(node, path, "nothing is held out: mark at least one start area or target `held_out: true`, for evaluation")
    if not starts or not targets:
        raise Invalid()
    return Tasks(tuple(starts), tuple(targets), seed or 0, line, column)


def _area(loader, m: dict, path: str, name: str, bounds):
    """The polygon or circle of an area mapping, as a Region of kind 'area', checked within the bounds."""
    has_polygon, has_circle = "polygon" in m, "circle" in m
    if has_polygon and has_circle:
        raise loader.fail(m["circle"], f"{path}.circle", "an area has a polygon or a circle, not both")
    if has_polygon:
        if isinstance(m["polygon"], yaml.SequenceNode) and len(m["polygon"].value) > MAX_AREA_VERTICES:
            raise loader.fail(m["polygon"], f"{path}.polygon", f"{len(m['polygon'].value)} vertices (limit {MAX_AREA_VERTICES}): an area is a rough outline")
        polygon, circle = loader.polygon(m["polygon"], f"{path}.polygon"), None
    else:
        polygon, circle = None, loader.circle(m["circle"], f"{path}.circle")
    area = Region(name=name, kind="area", torque_scale=1.0, polygon=polygon, circle=circle)
    (x0, y0), (x1, y1) = bounds
    lo, hi = _box(area)
    if lo[0] < x0 or lo[1] < y0 or hi[0] > x1 or hi[1] > y1:
        raise loader.fail(m["polygon" if has_polygon else "circle"], path, "the area reaches outside the bounds")
    return area


def _box(area) -> tuple[Point, Point]:
    if area.circle is not None:
        (cx, cy), r = area.circle
        return (cx - r, cy - r), (cx + r, cy + r)
    xs, ys = zip(*area.polygon)
    return (min(xs), min(ys)), (max(xs), max(ys))


def _starts(loader, node: yaml.Node, path: str, bounds, robot) -> list[StartArea]:
    items = loader.sequence(node, path)
    if not items:
        raise loader.fail(node, path, "at least one start area is needed")
    if len(items) > MAX_START_AREAS:
        raise loader.fail(node, path, f"{len(items)} start areas (limit {MAX_START_AREAS}): merge neighbouring ones")
    out, seen = [], {}
    allowed, required = keys_of("tasks", "starts")
    for i, item in enumerate(items):
        sub = f"{path}[{i}]"
        try:
            m = loader.keys(item, sub, allowed, required)
            if "polygon" not in m and "circle" not in m:
                raise loader.fail(item, sub, "a start area needs a 'polygon' or a 'circle'")
            name = loader.text(m["name"], f"{sub}.name") if "name" in m else None
            heading = loader.optional(loader.point, m, "heading_deg", sub, (-180.0, 180.0))
            held_out = loader.optional(loader.boolean, m, "held_out", sub, False)
            area = _area(loader, m, sub, name or f"start-{i}", bounds)
        except Invalid:
            continue
        if name is None:
            continue
        if heading[0] > heading[1]:
            loader.report(m["heading_deg"], f"{sub}.heading_deg", f"[low, high] with low <= high, got {list(heading)}")
        if name in seen:
            loader.report(m["name"], f"{sub}.name", f"duplicate start area name '{name}' (first at line {seen[name]})")
        seen.setdefault(name, _mark(m["name"])[0])
        out.append(StartArea(name, area, heading, held_out, *_mark(item), sub))
    if len(out) < len(items):
        raise Invalid()
    return out


def _targets(loader, node: yaml.Node, path: str, bounds, robot, obstacles, seed: int) -> list[TaskTarget]:
    items = loader.sequence(node, path)
    if not items:
        raise loader.fail(node, path, "at least one target is needed")
    if len(items) > MAX_TASK_TARGETS:
        raise loader.fail(node, path, f"{len(items):,} targets (limit {MAX_TASK_TARGETS}): each costs one solve of the cost-to-go fields "
                          "(about 1 s and 18 MB on a 10 m world); list fewer, or split the world")
    allowed, _ = keys_of("tasks", "targets")
    out: list[TaskTarget] = []
    rng = np.random.default_rng(seed)
    failed = False
    for i, item in enumerate(items):
        sub = f"{path}[{i}]"
        try:
            m = loader.keys(item, sub, allowed)
            kinds = [k for k in ("position", "polygon", "circle") if k in m]
            if len(kinds) != 1:
                raise loader.fail(item, sub, "a target is a 'position', or an area ('polygon' or 'circle') with a 'count'" if not kinds
                                  else f"a target has one of position, polygon and circle, got {' and '.join(kinds)}")
            held_out = loader.optional(loader.boolean, m, "held_out", sub, False)
            line, column = _mark(item)
            if "position" in m:
                if "count" in m:
                    raise loader.fail(m["count"], f"{sub}.count", "count is for target areas (polygon or circle), not a position")
                p = loader.point(m["position"], f"{sub}.position")
                problem = placement_problem(bounds, obstacles, p)
                if problem is not None:
                    raise loader.fail(m["position"], f"{sub}.position", f"{list(p)} {problem}")
                drawn = [TaskTarget(p, held_out, sub, line, column)]
            else:
                count = loader.optional(loader.integer, m, "count", sub, 1)
                if count is None or not 1 <= count <= MAX_TASK_TARGETS:
                    raise loader.fail(m.get("count", item), f"{sub}.count", f"must be in [1, {MAX_TASK_TARGETS}], got {m['count'].value if 'count' in m else '?'}")
                area = _area(loader, m, sub, f"target-area-{i}", bounds)
                points = _draw(rng, area, count, robot.footprint_radius, obstacles)
                if points is None:
                    raise loader.fail(item, sub, f"no room for a target in this area: the robot's footprint (radius {robot.footprint_radius:g} m) "
                                      "fits nowhere in it clear of obstacles")
                drawn = [TaskTarget(p, held_out, f"{sub}, draw {k + 1} of {count}", line, column) for k, p in enumerate(points)]
        except Invalid:
            failed = True
            continue
        out.extend(drawn)
    if failed:
        raise Invalid()
    if len(out) > MAX_TASK_TARGETS:
        raise loader.fail(node, path, f"{len(out):,} targets (limit {MAX_TASK_TARGETS}): each costs one solve of the cost-to-go fields "
                          "(about 1 s and 18 MB on a 10 m world); draw fewer, or split the world")
    return out


def _draw(rng: np.random.Generator, area, count: int, footprint: float, obstacles) -> list[Point] | None:
    """`count` points uniform in `area` where the footprint clears every obstacle (rejection from the
    bounding box, in batches); None if DRAW_ATTEMPTS draws found none."""
    (lx, ly), (hx, hy) = _box(area)
    out: list[Point] = []
    tried = 0
    while len(out) < count and tried < DRAW_ATTEMPTS:
        batch = rng.uniform((lx, ly), (hx, hy), size=(256, 2))
        tried += len(batch)
        ok = area.distances(batch) == 0.0
        for obstacle in obstacles:
            ok &= obstacle.distances(batch) >= footprint
        out.extend((round(float(x), 4), round(float(y), 4)) for x, y in batch[ok][: count - len(out)])
    return out if len(out) == count else None
