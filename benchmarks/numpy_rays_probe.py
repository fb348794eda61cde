"""Range beams cast all at once in numpy, as Chipmunk casts them: a probe, not the sensor.

    python benchmarks/numpy_rays_probe.py [POSES]   (default 300 poses a world; about 30 s)

The range sensor costs two Chipmunk segment queries a beam and step (`Simulation.ray_distances`, one
C call each). The beams of a step share their start and the shapes do not move, so they could be
computed against every edge and circle in a few array operations instead. This probe does that with
Chipmunk's own arithmetic (cpShapeSegmentQuery: a start inside a shape is a hit at 0;
cpPolyShapeSegmentQuery's splitting planes, the last plane that passes winning; CircleSegmentQuery's
quadratic; the nearest hit below alpha 1), each operation in the same order on the same doubles,
then counts the beams where it differs from the C queries on every shipped world and times both in
the same run. It found them equal and the numpy form several times slower (docs/performance.md), so
the sensor keeps the C queries.
"""

from __future__ import annotations

import glob
import math
import sys
import time
from pathlib import Path

import numpy as np
import pymunk

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from pmrobot.physics.simulation import Simulation  # noqa: E402
from pmrobot.world.worldfile import load_world  # noqa: E402

TINY = sys.float_info.min
"""CPFLOAT_MIN, which cpvnormalize adds to a length before dividing by it"""


class StaticRays:
    """Beams against fixed pymunk shapes on the static body (polygons of radius 0, circles)."""

    def __init__(self, shapes: list[pymunk.Shape]):
        normals, points, previous, starts = [], [], [], []
        for shape in shapes:
            if isinstance(shape, pymunk.Poly):
                verts = [(v.x, v.y) for v in shape.get_vertices()]  # Chipmunk's hull, in its order
                starts.append(len(points))
                for i, (bx, by) in enumerate(verts):  # plane i: the edge from vertex i - 1 to vertex i
                    ax, ay = verts[i - 1]
                    vx, vy = by - ay, -(bx - ax)  # cpvrperp(cpvsub(b, a))
                    inverse = 1.0 / (np.sqrt(vx * vx + vy * vy) + TINY)  # cpvnormalize
                    normals.append((vx * inverse, vy * inverse))
                    points.append((bx, by))
                    previous.append((ax, ay))
        circles = [(s.offset.x, s.offset.y, s.radius) for s in shapes if isinstance(s, pymunk.Circle)]
        n, v0, prev = (np.asarray(x, dtype=float).reshape(-1, 2) for x in (normals, points, previous))
        self._nx, self._ny = n[:, 0], n[:, 1]
        self._v0x, self._v0y = v0[:, 0], v0[:, 1]
        self._v0n = self._v0x * self._nx + self._v0y * self._ny  # cpvdot(planes[i].v0, n)
        self._dt_min = self._nx * prev[:, 1] - self._ny * prev[:, 0]  # cpvcross(n, planes[i - 1].v0)
        self._dt_max = self._nx * self._v0y - self._ny * self._v0x  # cpvcross(n, planes[i].v0)
        self._starts = np.asarray(starts, dtype=np.intp)
        self._plane = np.arange(len(points))
        c = np.asarray(circles, dtype=float).reshape(-1, 3)
        self._cx, self._cy, self._r = c[:, 0], c[:, 1], c[:, 2]

    def cast(self, start: tuple[float, float], ends: np.ndarray) -> np.ndarray:
        """alpha (beams,) of the nearest hit from `start` to each of `ends` (beams, 2): 0 where the
        start lies inside a shape, 1 where nothing is hit below 1."""
        ax, ay = start
        bx, by = ends[:, :1], ends[:, 1:]
        alpha = np.ones(len(ends))
        with np.errstate(divide="ignore", invalid="ignore"):
            if len(self._starts):
                nx, ny = self._nx, self._ny
                outside = (nx * (ax - self._v0x) + ny * (ay - self._v0y)) > 0.0  # cpPolyShapePointQuery
                if not np.logical_or.reduceat(outside, self._starts).all():
                    return np.zeros(len(ends))
                an = ax * nx + ay * ny
                d = an - self._v0n
                t = d / (an - (bx * nx + by * ny))
                dt = nx * (ay * (1.0 - t) + by * t) - ny * (ax * (1.0 - t) + bx * t)  # cpvcross(n, cpvlerp(a, b, t))
                ok = ~(d < 0.0) & ~(t < 0.0) & ~(1.0 < t) & (self._dt_min <= dt) & (dt <= self._dt_max)
                last = np.maximum.reduceat(np.where(ok, self._plane, -1), self._starts, axis=1)
                hits = np.take_along_axis(t, np.maximum(last, 0), axis=1)
                alpha = np.minimum(alpha, np.where(last >= 0, hits, 1.0).min(axis=1))
            if len(self._r):
                dax, day = ax - self._cx, ay - self._cy
                if (np.sqrt(dax * dax + day * day) - self._r <= 0.0).any():  # cpCircleShapePointQuery
                    return np.zeros(len(ends))
                dbx, dby = bx - self._cx, by - self._cy
                daa, dab, dbb = dax * dax + day * day, dax * dbx + day * dby, dbx * dbx + dby * dby
                qa, qb = daa - 2.0 * dab + dbb, dab - daa
                det = qb * qb - qa * (daa - self._r * self._r)
                t = (-qb - np.sqrt(det)) / qa
                ok = (det >= 0.0) & (0.0 <= t) & (t <= 1.0)
                alpha = np.minimum(alpha, np.where(ok, t, 1.0).min(axis=1))
        return alpha


def numpy_beams(sim: Simulation, rays: tuple[StaticRays, StaticRays], angles, reach: float) -> tuple[list[float], list[float]]:
    x, y = sim.position
    ends = np.array([(x + reach * math.cos(a), y + reach * math.sin(a)) for a in angles]).reshape(-1, 2)
    out = [np.where(alpha < 1.0, alpha * reach, reach).tolist() for alpha in (r.cast((x, y), ends) for r in rays)]
    return out[0], out[1]


def rays_of(sim: Simulation) -> tuple[StaticRays, StaticRays]:
    """The static solids (walls, obstacles) and the danger shapes of a simulation's space."""
    solid = [s for s in sim.space.static_body.shapes if not s.sensor]
    danger = [s for s in sim.space.static_body.shapes if s.sensor and getattr(s, "region", None) is not None and s.region.kind == "danger"]
    return StaticRays(solid), StaticRays(danger)


def main(poses: int = 300, beams: int = 16, reach: float = 3.0) -> None:
    total = differ = 0
    for path in sorted(glob.glob(str(ROOT / "worlds" / "*.yaml"))):
        world = load_world(path)
        sim = Simulation(world)
        rays = rays_of(sim)
        rng = np.random.default_rng(0)
        (x0, y0), (x1, y1) = world.bounds
        for _ in range(poses):
            sim.reset(position=(rng.uniform(x0, x1), rng.uniform(y0, y1)), heading=0.0)
            angles = rng.uniform(-math.pi, math.pi, beams)
            a, b = numpy_beams(sim, rays, angles, reach), sim.ray_distances(angles, reach)
            for u, v in zip(a[0] + a[1], b[0] + b[1]):
                total += 1
                differ += u != v
    print(f"{total:,} beams on the shipped worlds: {differ} differ from Chipmunk's segment queries")
    sim = Simulation(load_world(ROOT / "worlds" / "paper.yaml"))
    rays, angles = rays_of(sim), np.linspace(-3.0, 3.0, beams)
    ours, chipmunks = "numpy, all beams at once", "Chipmunk's C queries"
    times = {}
    for name, cast in ((ours, lambda: numpy_beams(sim, rays, angles, reach)), (chipmunks, lambda: sim.ray_distances(angles, reach))):
        began = time.perf_counter()
        for _ in range(2000):
            cast()
        times[name] = (time.perf_counter() - began) / 2000 * 1e6
    for name, us in times.items():
        print(f"{name:<26} {us:7.1f} us for {beams} beams and both kinds (paper world)")
    print(f"numpy over the C queries: {times[ours] / times[chipmunks]:.2f}x")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 300)
