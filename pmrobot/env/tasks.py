"""Tasks of a world with a `tasks:` section: where a start may be drawn, the checks that need the
grid (room for the footprint, every target reachable from every start area), and the draws.

A start is drawn among the places of a start area where the robot's footprint clears every obstacle
and wall by START_CLEARANCE_M and from which every target of the world can be reached: the nodes of a
grid over the bounds at the fields' resolution, labelled into connected components of free nodes.
Training draws a training start area and a training target uniformly; evaluation runs the held-out
combinations (`Tasks.held_out_combinations`) in turn, each start drawn with its own seed. Every draw
is a function of its seed alone, so that runs are deterministic and resumable.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from pmrobot.env.fields import clearance_of, grid_points
from pmrobot.files.yamlread import Problem
from pmrobot.world.taskfile import StartArea, TaskTarget
from pmrobot.world.worldfile import World, WorldError

START_CLEARANCE_M = 0.02
"""a drawn start keeps the footprint this far from obstacles and walls (no contact at the start)"""
MIN_TARGET_SEPARATION = 2.0
"""a start is drawn at least this many target radii from its target (an episode, not an arrival)"""
MAX_GRID_NODES = 4_000_000
"""the task grid's nodes: its spacing coarsens on large maps to stay within this"""


@dataclass(frozen=True)
class Task:
    """One episode's start pose and target."""

    start: tuple[float, float]
    heading_deg: float
    target: tuple[float, float]
    start_area: str = ""
    target_origin: str = ""
    held_out: bool = False

    def options(self) -> dict:
        """The `WorldEnv.reset` options that run this task."""
        return {"start": [*self.start, self.heading_deg], "target": list(self.target)}

    def label(self) -> str:
        return f"{self.start_area} ({self.start[0]:.2f}, {self.start[1]:.2f}) -> ({self.target[0]:.2f}, {self.target[1]:.2f})"


class TaskSet:
    """The drawable starts of a world's tasks, checked: WorldError, with every problem at its line, if
    a start area has no room for the footprint or a target cannot be reached from a start area."""

    def __init__(self, world: World, resolution_m: float = 0.05):
        if world.tasks is None:
            raise ValueError(f"world '{world.name}' has no tasks section")
        self.world, self.tasks = world, world.tasks
        xs, ys, points = grid_points(world, resolution_m, MAX_GRID_NODES)
        nx, ny, resolution = len(xs), len(ys), max(xs[1] - xs[0], ys[1] - ys[0])
        footprint = world.robot.footprint_radius
        free = clearance_of(world, points) >= footprint + START_CLEARANCE_M
        from scipy.ndimage import label

        labels, _ = label(free.reshape(ny, nx))
        labels = labels.ravel()
        problems: list[Problem] = []
        # The component(s) of each target: free nodes within its radius, or the nearest free node.
        target_labels = []
        for t in self.tasks.targets:
            d = np.hypot(points[:, 0] - t.position[0], points[:, 1] - t.position[1])
            near = labels[(d <= max(world.target_radius, resolution)) & free]
            if not len(near) and free.any():
                nearest = np.argmin(np.where(free, d, np.inf))
                near = labels[[nearest]] if d[nearest] <= footprint + resolution else near
            if not len(near):
                problems.append(self._problem(t, f"target {list(t.position)} ({t.origin}): the robot's footprint "
                                                  f"(radius {footprint:g} m) cannot stand there"))
            target_labels.append(set(near.tolist()))
        self._candidates: dict[str, np.ndarray] = {}
        for area in self.tasks.starts:
            inside = (np.asarray(area.shape.distances(points)) == 0.0) & free
            if not inside.any():
                problems.append(self._problem(area, f"start area '{area.name}' has no room for the robot's footprint (radius "
                                                    f"{footprint:g} m, {START_CLEARANCE_M:g} m clear of obstacles and walls)"))
                continue
            reaches = inside.copy()
            for t, wanted in zip(self.tasks.targets, target_labels):
                ok = np.isin(labels, list(wanted)) if wanted else np.zeros_like(inside)
                if wanted and not (inside & ok).any():
                    problems.append(self._problem(area, f"target {list(t.position)} ({t.origin}) cannot be reached from start area "
                                                        f"'{area.name}': obstacles or walls close every way for the footprint"))
                reaches &= ok
            if reaches.any():
                self._candidates[area.name] = points[reaches]
        if problems:
            raise WorldError(problems)

    def _problem(self, item: StartArea | TaskTarget, message: str) -> Problem:
        path = item.path if isinstance(item, StartArea) else item.origin.split(",")[0]
        return Problem(self.world.source, item.line, item.column, path, message)

    def draw(self, rng: np.random.Generator, area: StartArea, target: TaskTarget) -> Task:
        """A start in `area` (uniform among its drawable places, at least MIN_TARGET_SEPARATION target
        radii from the target; the farthest place if none is) and a heading in its range."""
        candidates = self._candidates[area.name]
        distance = np.hypot(candidates[:, 0] - target.position[0], candidates[:, 1] - target.position[1])
        far = distance > MIN_TARGET_SEPARATION * self.world.target_radius
        pool = candidates[far] if far.any() else candidates[[int(np.argmax(distance))]]
        x, y = pool[int(rng.integers(len(pool)))]
        low, high = area.heading_deg
        heading = float(rng.uniform(low, high)) if high > low else float(low)
        return Task((round(float(x), 6), round(float(y), 6)), round(heading, 6), target.position, area.name, target.origin,
                    area.held_out or target.held_out)

    def training_task(self, rng: np.random.Generator) -> Task:
        """A training start area and target, uniformly, then a start in the area."""
        starts, targets = self.tasks.training_starts(), self.tasks.training_targets()
        area = starts[int(rng.integers(len(starts)))]
        target = targets[int(rng.integers(len(targets)))]
        return self.draw(rng, area, target)

    def held_out_tasks(self, count: int, seed: int = 0) -> list[Task]:
        """`count` evaluation tasks: the held-out combinations in turn, the k-th start drawn with seed (seed, k)."""
        combinations = self.tasks.held_out_combinations()
        return [self.draw(np.random.default_rng([seed, k]), *combinations[k % len(combinations)]) for k in range(count)]


@functools.lru_cache(maxsize=8)
def task_set(world: World, resolution_m: float = 0.05) -> TaskSet:
    """The world's TaskSet, cached per world (a few tenths of a second on a 10 m world)."""
    return TaskSet(world, resolution_m)
