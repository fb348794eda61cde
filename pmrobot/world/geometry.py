"""Plane geometry: what the world loader needs to validate polygons and circles, and the segment
and distance queries the sensors use.

Plain tuples and pure Python, except `PolygonDistances` (many points at once, numpy); no pymunk.
The simulation hands the same shapes to pymunk for collisions and terrain queries.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

Point = tuple[float, float]


def signed_area(polygon: Sequence[Point]) -> float:
    """Shoelace area: positive for counter-clockwise vertices, negative for clockwise."""
    n = len(polygon)
    return 0.5 * sum(polygon[i][0] * polygon[(i + 1) % n][1] - polygon[(i + 1) % n][0] * polygon[i][1] for i in range(n))


def collinear(points: Sequence[Point]) -> bool:
    """Whether every vertex lies on one straight line (within rounding)."""
    a = points[0]
    b = max(points, key=lambda p: (p[0] - a[0]) ** 2 + (p[1] - a[1]) ** 2)
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0:
        return True
    return all(abs(_orientation(a, b, p)) <= 1e-9 * length * max(length, 1.0) for p in points)


def _orientation(a: Point, b: Point, c: Point) -> float:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _on_segment(a: Point, b: Point, p: Point) -> bool:
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


def segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool:
    """True if closed segments ab and cd share at least one point."""
    o1, o2 = _orientation(a, b, c), _orientation(a, b, d)
    o3, o4 = _orientation(c, d, a), _orientation(c, d, b)
    if ((o1 > 0 > o2) or (o1 < 0 < o2)) and ((o3 > 0 > o4) or (o3 < 0 < o4)):
        return True
    return (
        (o1 == 0 and _on_segment(a, b, c))
        or (o2 == 0 and _on_segment(a, b, d))
        or (o3 == 0 and _on_segment(c, d, a))
        or (o4 == 0 and _on_segment(c, d, b))
    )


def _candidate_pairs(polygon: Sequence[Point]) -> list[tuple[int, int]]:
    """The pairs of edges (i < j) whose bounding boxes overlap, in (i, j) order: the only ones that
    can cross or touch. numpy, in blocks of rows, so that a polygon of thousands of vertices costs
    a fraction of a second rather than the n^2 / 2 exact tests."""
    import numpy as np

    pts = np.asarray(polygon, dtype=float)
    nxt = np.roll(pts, -1, axis=0)
    lo, hi = np.minimum(pts, nxt), np.maximum(pts, nxt)
    n = len(pts)
    pairs: list[tuple[int, int]] = []
    block = max(1, 2_000_000 // max(n, 1))
    for start in range(0, n, block):
        stop = min(n, start + block)
        overlap = np.all((lo[start:stop, None, :] <= hi[None, :, :]) & (lo[None, :, :] <= hi[start:stop, None, :]), axis=2)
        overlap &= np.arange(n)[None, :] > np.arange(start, stop)[:, None]  # j > i
        i, j = np.nonzero(overlap)
        pairs.extend(zip((i + start).tolist(), j.tolist()))
    return pairs


def self_intersection(polygon: Sequence[Point]) -> tuple[int, int] | None:
    """The first pair of edges (i, j) of a closed polygon that cross or touch, else None.

    Edge i joins vertex i to vertex i+1. Adjacent edges share a vertex and are only reported if they
    fold back onto each other. Only pairs whose bounding boxes overlap are tested exactly.
    """
    n = len(polygon)
    edges = [(polygon[i], polygon[(i + 1) % n]) for i in range(n)]
    for i, j in _candidate_pairs(polygon):
        (a, b), (c, d) = edges[i], edges[j]
        if j == i + 1 or (i == 0 and j == n - 1):
            # Adjacent: they meet at the shared vertex; a problem only if they overlap.
            shared, p, q = (b, a, d) if j == i + 1 else (a, b, c)
            if _orientation(p, shared, q) == 0 and (
                (p[0] - shared[0]) * (q[0] - shared[0]) + (p[1] - shared[1]) * (q[1] - shared[1]) > 0
            ):
                return i, j
            continue
        if segments_intersect(a, b, c, d):
            return i, j
    return None


def simplify_closed(polygon: Sequence[Point], tolerance: float) -> list[Point]:
    """Ramer-Douglas-Peucker on a closed polygon: the vertices to keep so that no dropped vertex is
    farther than `tolerance` from the kept outline. Vertex 0 and the vertex farthest from it always
    stay; the two chains between them are simplified on their own (numpy, a stack, no recursion)."""
    import numpy as np

    pts = np.asarray(polygon, dtype=float)
    n = len(pts)
    far = int(np.argmax(((pts - pts[0]) ** 2).sum(axis=1)))
    keep = np.zeros(n, dtype=bool)
    keep[[0, far]] = True
    ring = np.vstack([pts, pts[:1]])  # index n is vertex 0 again
    stack = [(0, far), (far, n)]
    while stack:
        i, j = stack.pop()
        if j - i < 2:
            continue
        a, b, inner = ring[i], ring[j], ring[i + 1 : j]
        ab = b - a
        length = math.hypot(*ab)
        if length == 0:
            d = np.hypot(*(inner - a).T)
        else:
            d = np.abs(ab[0] * (inner[:, 1] - a[1]) - ab[1] * (inner[:, 0] - a[0])) / length
        k = int(np.argmax(d))
        if d[k] > tolerance:
            m = i + 1 + k
            keep[m % n] = True
            stack += [(i, m), (m, j)]
    return [tuple(map(float, q)) for q in pts[keep]]


def point_in_polygon(p: Point, polygon: Sequence[Point]) -> bool:
    """Even-odd rule; points exactly on an edge may go either way."""
    x, y = p
    inside = False
    n = len(polygon)
    for i in range(n):
        (x1, y1), (x2, y2) = polygon[i], polygon[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def distance_to_segment(p: Point, a: Point, b: Point) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def distance_to_polygon(p: Point, polygon: Sequence[Point]) -> float:
    """Distance from p to the filled polygon: 0 inside, else to the nearest edge."""
    if point_in_polygon(p, polygon):
        return 0.0
    n = len(polygon)
    return min(distance_to_segment(p, polygon[i], polygon[(i + 1) % n]) for i in range(n))


def _segment_crossings(a: Point, b: Point, polygon: Sequence[Point]) -> list[float]:
    """Parameters t in (0, 1) where segment a->b crosses the polygon's edges."""
    out = []
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = len(polygon)
    for i in range(n):
        (x1, y1), (x2, y2) = polygon[i], polygon[(i + 1) % n]
        ex, ey = x2 - x1, y2 - y1
        denom = dx * ey - dy * ex
        if denom == 0:
            continue
        t = ((x1 - a[0]) * ey - (y1 - a[1]) * ex) / denom
        s = ((x1 - a[0]) * dy - (y1 - a[1]) * dx) / denom
        if 0 < t < 1 and 0 <= s <= 1:
            out.append(t)
    return out


def length_inside_polygon(a: Point, b: Point, polygon: Sequence[Point]) -> float:
    """Length of the segment a->b that lies inside a simple polygon (concave allowed)."""
    ts = sorted({0.0, 1.0, *_segment_crossings(a, b, polygon)})
    length = math.dist(a, b)
    inside = 0.0
    for t0, t1 in zip(ts, ts[1:]):
        mid = (t0 + t1) / 2
        if point_in_polygon((a[0] + mid * (b[0] - a[0]), a[1] + mid * (b[1] - a[1])), polygon):
            inside += (t1 - t0) * length
    return inside


def length_inside_circle(a: Point, b: Point, center: Point, radius: float) -> float:
    """Length of the segment a->b that lies inside a circle."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    fx, fy = a[0] - center[0], a[1] - center[1]
    qa = dx * dx + dy * dy
    if qa == 0:
        return 0.0
    qb = 2 * (fx * dx + fy * dy)
    qc = fx * fx + fy * fy - radius * radius
    disc = qb * qb - 4 * qa * qc
    if disc <= 0:
        return 0.0
    root = math.sqrt(disc)
    t0, t1 = max(0.0, (-qb - root) / (2 * qa)), min(1.0, (-qb + root) / (2 * qa))
    return max(0.0, t1 - t0) * math.sqrt(qa)


class PolygonDistances:
    """`distance_to_polygon` for many points at once (numpy): `PolygonDistances(polygon)(points)`,
    an (N, 2) array in, an (N,) array out. The edges are prepared once per polygon."""

    def __init__(self, polygon: Sequence[Point]):
        import numpy as np

        self.a = np.asarray(polygon, dtype=float)  # (E, 2)
        self.b = np.roll(self.a, -1, axis=0)
        self.ab = self.b - self.a
        self.ab2 = (self.ab * self.ab).sum(-1)
        self.dy = np.where(self.ab[:, 1] == 0, 1.0, self.ab[:, 1])

    def _edges(self, points):
        """Per point and edge: the nearest point of the edge (N, E, 2) and its distance (N, E); and
        whether each point lies inside (N,), by the even-odd rule."""
        import numpy as np

        a, b, ab = self.a, self.b, self.ab
        p = np.asarray(points, dtype=float)[:, None, :]  # (N, 1, 2)
        t = np.clip(((p - a) * ab).sum(-1) / self.ab2, 0.0, 1.0)  # (N, E)
        nearest = a + t[..., None] * ab
        d = np.sqrt(((p - nearest) ** 2).sum(-1))
        x, y = p[:, 0, 0:1], p[:, 0, 1:2]  # (N, 1)
        crosses = ((a[:, 1] > y) != (b[:, 1] > y)) & (x < a[:, 0] + (y - a[:, 1]) * ab[:, 0] / self.dy)
        return nearest, d, crosses.sum(axis=1) % 2 == 1

    def __call__(self, points):
        import numpy as np

        best, inside = self._nearest_edge(points)
        return np.where(inside, 0.0, best)

    def signed_one(self, px: float, py: float) -> float:
        """`signed` for one point, in plain floats: the arithmetic of `_by_edge` in its order, so the
        same bits, without numpy's cost per call (tens of microseconds for a handful of edges)."""
        edges = self.__dict__.get("_plain")
        if edges is None:
            edges = self._plain = [tuple(float(v) for v in row) for row in zip(self.a[:, 0], self.a[:, 1], self.b[:, 1], self.ab[:, 0], self.ab[:, 1], self.ab2, self.dy)]
        best, odd = math.inf, False
        for ax, ay, by, abx, aby, ab2, dy in edges:
            t = min(max(((px - ax) * abx + (py - ay) * aby) / ab2, 0.0), 1.0)
            ex, ey = px - (ax + t * abx), py - (ay + t * aby)
            d = math.sqrt(ex * ex + ey * ey)
            if d < best:
                best = d
            if ((ay > py) != (by > py)) and px < ax + (py - ay) * abx / dy:
                odd = not odd
        return -best if odd else best

    def signed(self, points):
        """Distances to the boundary, negative inside: (N,) for (N, 2) points."""
        import numpy as np

        best, inside = self._nearest_edge(points)
        return np.where(inside, -best, best)

    def _nearest_edge(self, points):
        """(distance to the nearest edge (N,), inside (N,))."""
        import numpy as np

        points = np.asarray(points, dtype=float)
        if len(points) >= 256 and len(self.a) >= 16:
            return self._by_edge(points)
        _, d, inside = self._edges(points)
        return d.min(axis=1), inside

    def _by_edge(self, points):
        """`_nearest_edge` for many points, one edge at a time (the same arithmetic, so the same bits):
        memory of a few arrays of N instead of (N, E, 2), so that a grid of nodes against a polygon
        of thousands of vertices takes seconds rather than minutes."""
        import numpy as np

        px, py = points[:, 0], points[:, 1]
        best = np.full(len(points), np.inf)
        odd = np.zeros(len(points), dtype=bool)
        for (ax, ay), (_, by), (abx, aby), ab2, dy in zip(self.a, self.b, self.ab, self.ab2, self.dy):
            t = np.clip(((px - ax) * abx + (py - ay) * aby) / ab2, 0.0, 1.0)
            d = np.sqrt((px - (ax + t * abx)) ** 2 + (py - (ay + t * aby)) ** 2)
            np.minimum(best, d, out=best)
            odd ^= ((ay > py) != (by > py)) & (px < ax + (py - ay) * abx / dy)
        return best, odd

    def with_nearest(self, points):
        """(distances (N,), nearest boundary points (N, 2)): the distances as `__call__` gives them."""
        import numpy as np

        nearest, d, inside = self._edges(points)
        k = d.argmin(axis=1)
        rows = np.arange(len(k))
        return np.where(inside, 0.0, d[rows, k]), nearest[rows, k]
