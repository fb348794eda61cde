"""The robot in a pymunk space: wheel torques become forces at the wheel contact points.

The body carries the effective mass `M + 2 Iw/r^2` and moment `Iv + 2 Iw l^2/r^2` (docs/physics.md).
Each wheel pushes along the heading with `(k/r)·s·u − (c/r²)·v_wheel`, `s` the terrain scale under
that wheel. The wheels' side friction is a constraint: the body never slips sideways (its velocity
is kept along its heading), except for the push of a collision, which lasts one substep.

Accuracy: explicit force integration is first order and drifts from the state-space model by
centimetres over seconds. So the body's `velocity_func` applies the wheel forces averaged exactly
over each substep (the mean of the exponential approach of `v` and `phidot` to their steady state),
and its `position_func` corrects pymunk's Euler step of the pose by the exact displacement along the
heading inside the substep (Gauss-Legendre). Both keep pymunk's own position update, so the
contact solver's penetration correction (`v_bias`) still acts. The terrain under each wheel is
sampled once per control step, at its start.

Substeps: the wheel model is exact whatever the step length, so substeps only matter for contacts.
With `adaptive` (the default) a control step is one pymunk step when no solid shape lies within
the distance the robot can travel in it (plus `CONTACT_MARGIN`), and `substeps` steps otherwise.
"""

from __future__ import annotations

import contextlib
import math
from math import inf as INFINITY

import numpy as np
import pymunk
import pymunk.autogeometry

from pmrobot.physics.chipmunk import NULL, body_handle, ffi, lib, shape_handle, space_handle
from pmrobot.world.region import Region
from pmrobot.world.worldfile import World

COLLISION_SLOP = 1e-3
"""allowed overlap of shapes [m]; pymunk's default 0.1 assumes pixels"""
WALL_THICKNESS = 1.0
"""[m] thick walls: no speed the robot can reach crosses one in a substep"""

ROBOT_CATEGORY, SOLID_CATEGORY, TERRAIN_CATEGORY, QUERY_CATEGORY, DANGER_CATEGORY = 1, 2, 4, 8, 16
ROBOT_TYPE, SOLID_TYPE = 1, 2

C_BUFFERS = ("_query", "_segment", "_ray_start", "_ray_end", "_body_vector")
"""a Simulation's C structs for its queries: not picklable, made anew on unpickling"""

CONTACT_MARGIN = 0.01
"""[m] added to the distance the robot can travel in a control step when deciding whether a contact
is possible (see `Simulation.step`)"""


def _gauss_legendre(n: int) -> tuple[tuple[float, float], ...]:
    """(node, weight) pairs of n-point Gauss-Legendre on [0, 1]."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    return tuple((float(x + 1) / 2, float(w) / 2) for x, w in zip(nodes, weights))


class ShapeQuery:
    """`Shape.point_query` through the same C call without pymunk's Python wrapper, which costs several
    times the query itself; returns (signed distance, nearest point x, y), through `pmrobot.physics.chipmunk`
    (pymunk's private API, checked at import); a test holds it equal to the public `point_query`.

    `vector` is a C `cpVect` the caller may fill and pass to several calls (`lib.cpShapePointQuery(handle,
    query.vector, query.info)`): converting a Python tuple costs about as much as the query itself."""

    def __init__(self):
        self.info = ffi.new("cpPointQueryInfo *")
        self.vector = ffi.new("cpVect *")[0]  # a struct that owns its memory: set .x and .y, pass it by value

    def __call__(self, shape: pymunk.Shape, point: tuple[float, float]) -> tuple[float, float, float]:
        vector = self.vector
        vector.x, vector.y = point
        distance = lib.cpShapePointQuery(shape_handle(shape), vector, self.info)
        nearest = self.info.point
        return distance, nearest.x, nearest.y


def c_filter(shape_filter: pymunk.ShapeFilter):
    """A pymunk ShapeFilter as a C `cpShapeFilter` struct, passed by value to the space's queries
    without the conversion of a Python tuple at every call."""
    return ffi.new("cpShapeFilter *", (shape_filter.group, shape_filter.categories, shape_filter.mask))[0]


SOLID_FILTER = c_filter(pymunk.ShapeFilter(categories=QUERY_CATEGORY, mask=SOLID_CATEGORY))
DANGER_FILTER = c_filter(pymunk.ShapeFilter(categories=QUERY_CATEGORY, mask=DANGER_CATEGORY))
"""the queries' filters as C structs, the same as a Simulation's `_solid_query` and `_danger_query`"""


def convex_pieces(polygon: tuple[tuple[float, float], ...]) -> list[list[tuple[float, float]]]:
    """Convex pieces of a simple counter-clockwise polygon (a convex one is returned whole).

    `pymunk.Poly` takes the convex hull of what it is given, which would fill in a concave
    obstacle; so concave polygons are decomposed first.
    """
    n = len(polygon)
    turns = [
        (polygon[(i + 1) % n][0] - polygon[i][0]) * (polygon[(i + 2) % n][1] - polygon[i][1])
        - (polygon[(i + 1) % n][1] - polygon[i][1]) * (polygon[(i + 2) % n][0] - polygon[i][0])
        for i in range(n)
    ]
    if all(t >= 0 for t in turns):
        return [list(polygon)]
    closed = [*polygon, polygon[0]]
    return [[tuple(p) for p in piece[:-1]] for piece in pymunk.autogeometry.convex_decomposition(closed, 0.0)]


class Simulation:
    """One robot in one world. `step(u_r, u_l)` holds the torques for `dt` seconds.

    Read-outs (the robot's pose and what lies under its wheels) are the only way tasks see the
    simulation; see `state`, `position`, `heading`, `speed`, `yaw_rate`, `wheel_scales`.
    """

    def __init__(self, world: World, dt: float = 0.1, substeps: int = 4, adaptive: bool = True):
        if dt <= 0 or substeps < 1:
            raise ValueError("dt must be positive and substeps at least 1")
        self.world = world
        self.dt = dt
        self.substeps = substeps
        self.adaptive = adaptive
        p = world.robot
        self.mass = p.mass + 2 * p.wheel_inertia / p.wheel_radius**2
        self.moment = p.inertia + 2 * p.wheel_inertia * p.half_track**2 / p.wheel_radius**2
        self._half_track = p.half_track
        self._force_per_torque = p.drive_gain / p.wheel_radius  # N per unit torque input
        self._damping = p.wheel_friction / p.wheel_radius**2  # N per m/s of wheel ground speed
        self._speed_rate = 2 * self._damping / self.mass  # 1/s, speed's rate of approach to steady state
        self._yaw_rate_rate = 2 * self._damping * p.half_track**2 / self.moment  # 1/s, yaw rate's
        self._substep = self._step_constants(dt / substeps, 3)
        self._whole_step = self._step_constants(dt, 5)  # one pymunk step per control step
        self._c_buffers()
        self._build_space()
        self.reset()

    # -- construction -------------------------------------------------------------------------

    def _step_constants(self, h: float, nodes: int) -> tuple:
        """What the wheel callbacks need for a pymunk step of h seconds."""
        a, b = self._speed_rate, self._yaw_rate_rate
        ea, eb = math.exp(-a * h), math.exp(-b * h)
        quadrature = tuple(
            (weight * h, t * h, math.exp(-a * t * h), (1 - math.exp(-b * t * h)) / b) for t, weight in _gauss_legendre(nodes)
        )
        # step, mean over it of exp(-a t) and exp(-b t), integral of exp(-b t), quadrature
        return h, (1 - ea) / (a * h), (1 - eb) / (b * h), (1 - eb) / b, quadrature

    def _c_buffers(self) -> None:
        """The C structs the queries fill and pass (C_BUFFERS; rebuilt on unpickling)."""
        self._query = ShapeQuery()
        self._segment = ffi.new("cpSegmentQueryInfo *")  # Space.segment_query_first's result, without its wrapper
        self._ray_start, self._ray_end = ffi.new("cpVect *")[0], ffi.new("cpVect *")[0]
        self._body_vector = ffi.new("cpVect *")[0]  # the wheel model's new position and velocity

    def _build_space(self) -> None:
        space = pymunk.Space()
        space.collision_slop = COLLISION_SLOP
        self.space = space
        static = space.static_body
        solid = pymunk.ShapeFilter(categories=SOLID_CATEGORY)
        terrain = pymunk.ShapeFilter(categories=TERRAIN_CATEGORY, mask=QUERY_CATEGORY)
        self._terrain_query = pymunk.ShapeFilter(categories=QUERY_CATEGORY, mask=TERRAIN_CATEGORY)
        self._solid_query = pymunk.ShapeFilter(categories=QUERY_CATEGORY, mask=SOLID_CATEGORY)
        self._danger_query = pymunk.ShapeFilter(categories=QUERY_CATEGORY, mask=DANGER_CATEGORY)
        danger = pymunk.ShapeFilter(categories=TERRAIN_CATEGORY | DANGER_CATEGORY, mask=QUERY_CATEGORY)

        (x0, y0), (x1, y1) = self.world.bounds
        t = WALL_THICKNESS
        walls = [
            [(x0 - t, y0 - t), (x1 + t, y0 - t), (x1 + t, y0), (x0 - t, y0)],
            [(x0 - t, y1), (x1 + t, y1), (x1 + t, y1 + t), (x0 - t, y1 + t)],
            [(x0 - t, y0), (x0, y0), (x0, y1), (x0 - t, y1)],
            [(x1, y0), (x1 + t, y0), (x1 + t, y1), (x1, y1)],
        ]
        shapes = [pymunk.Poly(static, wall) for wall in walls]
        self._shapes_of_region = []
        self._handles_of_region = []  # the same shapes' C handles (region_distances)
        self._terrain_shapes = []  # (bounding box, sensor shape) of every slippery and danger piece
        for region in self.world.regions:
            pieces = self._region_shapes(static, region)
            self._shapes_of_region.append(pieces)
            self._handles_of_region.append([shape_handle(shape) for shape in pieces])
            for shape in pieces:
                if region.kind == "obstacle":
                    shapes.append(shape)
                else:
                    shape.sensor = True
                    shape.filter = danger if region.kind == "danger" else terrain
                    shape.region = region
                    space.add(shape)
                    bb = shape.cache_bb()
                    self._terrain_shapes.append(((bb.left, bb.bottom, bb.right, bb.top), shape, shape_handle(shape)))
        for shape in shapes:
            shape.filter = solid
            shape.collision_type = SOLID_TYPE
            shape.elasticity = 0.0
            shape.friction = 0.2
            space.add(shape)

        body = pymunk.Body(self.mass, self.moment)
        body.velocity_func = self._update_velocity
        body.position_func = self._update_position
        shape = pymunk.Circle(body, self.world.robot.footprint_radius)
        shape.filter = pymunk.ShapeFilter(categories=ROBOT_CATEGORY, mask=SOLID_CATEGORY)
        shape.collision_type = ROBOT_TYPE
        shape.elasticity = 0.0  # a bumper, not a ball: no bounce-back launch
        shape.friction = 0.2
        space.add(body, shape)
        self.body, self.shape = body, shape
        self._b = body_handle(body)  # pymunk's C handle of the body (the wheel callbacks and read-outs use it)
        self._s = space_handle(space)  # ... and of the space (its step and queries)
        space.on_collision(ROBOT_TYPE, SOLID_TYPE, begin=self._on_contact)

    @staticmethod
    def _region_shapes(static: pymunk.Body, region: Region) -> list[pymunk.Shape]:
        if region.circle is not None:
            center, radius = region.circle
            return [pymunk.Circle(static, radius, center)]
        return [pymunk.Poly(static, piece) for piece in convex_pieces(region.polygon)]

    def _on_contact(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data) -> None:
        self.collisions += 1

    # -- the wheel model, called by pymunk every substep ---------------------------------------

    def _update_position(self, body: pymunk.Body, h: float) -> None:
        b = self._b  # the getters and setters without their Python wrappers
        phi = lib.cpBodyGetAngle(b)
        c, s = math.cos(phi), math.sin(phi)
        velocity = lib.cpBodyGetVelocity(b)
        v = velocity.x * c + velocity.y * s
        w = lib.cpBodyGetAngularVelocity(b)
        self._v0, self._w0 = v, w
        lib.cpBodyUpdatePosition(b, h)  # pymunk's Euler step, with the contact solver's bias velocity
        # Exact displacement along the heading within the substep, minus what Euler already moved.
        v_ss, w_ss = self._v_ss, self._w_ss
        _, _, _, phi_b, quadrature = self._constants
        dx = dy = 0.0
        dv, dw, cos, sin = v - v_ss, w - w_ss, math.cos, math.sin  # the loop's differences, computed once
        for weight, t, ea, eb in quadrature:
            speed = v_ss + dv * ea
            angle = phi + w_ss * t + dw * eb
            dx += weight * speed * cos(angle)
            dy += weight * speed * sin(angle)
        position = lib.cpBodyGetPosition(b)
        vector = self._body_vector
        vector.x, vector.y = position.x + dx - v * c * h, position.y + dy - v * s * h
        lib.cpBodySetPosition(b, vector)
        lib.cpBodySetAngle(b, lib.cpBodyGetAngle(b) + w_ss * h + (w - w_ss) * phi_b - w * h)

    def _update_velocity(self, body: pymunk.Body, gravity, damping: float, h: float) -> None:
        v, w = self._v0, self._w0
        _, mean_a, mean_b, _, _ = self._constants
        # Wheel ground speeds averaged over the substep make the averaged wheel forces exact.
        v_mean = self._v_ss + (v - self._v_ss) * mean_a
        w_mean = self._w_ss + (w - self._w_ss) * mean_b
        l = self._half_track
        f_right = self._drive_right - self._damping * (v_mean + l * w_mean)
        f_left = self._drive_left - self._damping * (v_mean - l * w_mean)
        v += h * (f_right + f_left) / self.mass
        w += h * l * (f_right - f_left) / self.moment
        b = self._b
        phi = lib.cpBodyGetAngle(b)
        vector = self._body_vector  # a C struct filled in place: cheaper than converting a tuple
        vector.x, vector.y = v * math.cos(phi), v * math.sin(phi)
        lib.cpBodySetVelocity(b, vector)  # no lateral slip
        lib.cpBodySetAngularVelocity(b, w)

    # -- public API -----------------------------------------------------------------------------

    @contextlib.contextmanager
    def pymunk_integrators(self):
        """Within the block, the robot's body moves by pymunk's own integrators instead of the wheel
        model (no wheel forces): the bare cost of a pymunk step of this space, for `pmrobot bench`.
        The wheel model is back, and the robot reset, when the block ends."""
        body = self.body
        body.velocity_func, body.position_func = pymunk.Body.update_velocity, pymunk.Body.update_position
        try:
            self.reset()
            yield self.space
        finally:
            body.velocity_func, body.position_func = self._update_velocity, self._update_position
            self.reset()

    def reset(
        self,
        position: tuple[float, float] | None = None,
        heading: float | None = None,
        speed: float = 0.0,
        yaw_rate: float = 0.0,
    ) -> None:
        """Place the robot (default: the world's start pose, at rest). `heading` in radians."""
        body = self.body
        body.position = self.world.start_position if position is None else position
        body.angle = math.radians(self.world.start_heading_deg) if heading is None else heading
        body.velocity = (speed * math.cos(body.angle), speed * math.sin(body.angle))
        body.angular_velocity = yaw_rate
        body.force, body.torque = (0.0, 0.0), 0.0
        self.space.reindex_shapes_for_body(body)
        self.time = 0.0
        self.collisions = 0
        self.last_terrain: tuple[Region | None, Region | None] = self.wheel_terrain()
        """the regions under the (right, left) wheel that the last step used"""

    def rebuild(self) -> None:
        """A new pymunk space of the same world, the robot at its start pose: nothing of earlier
        episodes (the contact cache, the spatial index's history) carries into the next."""
        self._build_space()
        self.reset()

    def step(self, u_r: float, u_l: float) -> tuple[float, float]:
        """Hold wheel torques (u_r, u_l) for one control step; returns the wheel scales used."""
        self.last_terrain = right, left = self.wheel_terrain()
        s_r = 1.0 if right is None else right.torque_scale
        s_l = 1.0 if left is None else left.torque_scale
        self._drive_right = self._force_per_torque * s_r * u_r
        self._drive_left = self._force_per_torque * s_l * u_l
        drive = self._drive_right + self._drive_left
        turn = self._half_track * (self._drive_right - self._drive_left)
        self._v_ss = drive / (2 * self._damping)
        self._w_ss = turn / (2 * self._damping * self._half_track**2)
        # pymunk's Space.step is this C call and bookkeeping for shapes added or removed within a step
        # (none are) and for post-step callbacks (none are registered).
        if self.adaptive and not self._contact_possible():
            self._constants = self._whole_step
            lib.cpSpaceStep(self._s, self.dt)
        else:
            self._constants = self._substep
            h, space = self._substep[0], self._s
            for _ in range(self.substeps):
                lib.cpSpaceStep(space, h)
        self.time += self.dt
        return s_r, s_l

    def _contact_possible(self) -> bool:
        """Whether a solid shape lies within reach of the robot's footprint during this step.

        The speed moves monotonically from its present value towards its steady state, so the
        robot travels at most dt x the larger of the two; the footprint is a circle, so turning
        does not matter.
        """
        b = self._b
        velocity = lib.cpBodyGetVelocity(b)
        reach = self.dt * max(math.hypot(velocity.x, velocity.y), abs(self._v_ss)) + CONTACT_MARGIN + self.world.robot.footprint_radius
        position = lib.cpBodyGetPosition(b)
        # Space.point_query_nearest without its wrapper: the C call, NULL when nothing is in reach.
        return lib.cpSpacePointQueryNearest(self._s, position, reach, SOLID_FILTER, self._query.info) != NULL

    # Read-outs call pymunk's C getters directly (the values of body.position etc., without the
    # Python wrappers' Vec2d objects).

    @property
    def position(self) -> tuple[float, float]:
        p = lib.cpBodyGetPosition(self._b)
        return p.x, p.y

    @property
    def heading(self) -> float:
        """phi [rad], counter-clockwise from +x, not wrapped."""
        return lib.cpBodyGetAngle(self._b)

    @property
    def speed(self) -> float:
        """v [m/s], the velocity along the heading."""
        vx, vy = self.velocity
        angle = self.heading
        return vx * math.cos(angle) + vy * math.sin(angle)

    @property
    def velocity(self) -> tuple[float, float]:
        """(vx, vy) [m/s] in the world frame."""
        v = lib.cpBodyGetVelocity(self._b)
        return v.x, v.y

    @property
    def yaw_rate(self) -> float:
        """phidot [rad/s]."""
        return lib.cpBodyGetAngularVelocity(self._b)

    def state(self) -> np.ndarray:
        """[x, y, phi, v, phidot], the order of `model.POSE_NAMES`."""
        x, y = self.position
        return np.array([x, y, self.heading, self.speed, self.yaw_rate])

    def wheel_points(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """World positions of the (right, left) wheel contact points."""
        x, y = self.position
        angle = self.heading
        ox, oy = -math.sin(angle) * self._half_track, math.cos(angle) * self._half_track
        return (x - ox, y - oy), (x + ox, y + oy)

    def terrain_at(self, point: tuple[float, float]) -> Region | None:
        """The region of lowest torque scale containing `point`, or None on plain ground (the first
        such region in world order where scales tie)."""
        px, py = point
        found, vector, info, query = None, self._query.vector, self._query.info, lib.cpShapePointQuery
        vector.x, vector.y = px, py
        for (left, bottom, right, top), shape, handle in self._terrain_shapes:
            if left <= px <= right and bottom <= py <= top and query(handle, vector, info) < 0.0:
                if found is None or shape.region.torque_scale < found.torque_scale:
                    found = shape.region
        return found

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        for name in ("_b", "_s", "_handles_of_region", *C_BUFFERS):  # C handles: rebuilt on unpickling
            del state[name]
        state["_terrain_shapes"] = [piece[:2] for piece in state["_terrain_shapes"]]
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._b, self._s = body_handle(self.body), space_handle(self.space)
        self._handles_of_region = [[shape_handle(shape) for shape in pieces] for pieces in self._shapes_of_region]
        self._terrain_shapes = [(bb, shape, shape_handle(shape)) for bb, shape in self._terrain_shapes]
        self._c_buffers()

    def region_distances(self, point: tuple[float, float]) -> list[tuple[float, tuple[float, float]]]:
        """For each world region, in world order: (distance from `point` to it, nearest point).

        The distance is to the region's boundary, 0 inside; the nearest point is on the boundary.
        """
        vector, info, query, out = self._query.vector, self._query.info, lib.cpShapePointQuery, []
        vector.x, vector.y = point
        for handles in self._handles_of_region:
            best = INFINITY
            for handle in handles:  # the first of the nearest pieces
                d = query(handle, vector, info)
                if d < best:
                    best, nearest = d, info.point
                    x, y = nearest.x, nearest.y
            out.append((best if best > 0.0 else 0.0, (x, y)))
        return out

    def ray_distances(self, angles, reach: float) -> tuple[list[float], list[float]]:
        """Range-sensor beams from the robot's centre at world angles `angles` [rad], `reach` long, by
        pymunk segment queries: (distance to the first obstacle or wall, distance to the first danger
        region) per beam [m]; `reach` where a beam meets nothing, 0 for danger when the centre is in it."""
        # Space.segment_query_first without its wrapper: the same C call, NULL where nothing is hit.
        # The filters and both ends are C structs filled in place: converting Python tuples at each of the
        # 2 x len(angles) calls cost more than the queries. Where nothing is hit the C call leaves alpha
        # at 1 (its blank result), so alpha x reach is then reach itself.
        space, info, query, (x, y) = self._s, self._segment, lib.cpSpaceSegmentQueryFirst, self.position
        start, end, solid, danger, cos, sin = self._ray_start, self._ray_end, SOLID_FILTER, DANGER_FILTER, math.cos, math.sin
        start.x, start.y = x, y
        solids, dangers = [], []
        for angle in angles.tolist() if isinstance(angles, np.ndarray) else angles:  # Python floats: faster
            end.x = x + reach * cos(angle)
            end.y = y + reach * sin(angle)
            query(space, start, end, 0.0, solid, info)
            solids.append(info.alpha * reach)
            query(space, start, end, 0.0, danger, info)
            dangers.append(info.alpha * reach)
        return solids, dangers

    def wheel_terrain(self) -> tuple[Region | None, Region | None]:
        """The region under the (right, left) wheel (lowest scale where regions overlap), or None."""
        p = lib.cpBodyGetPosition(self._b)  # wheel_points, written out
        x, y, angle = p.x, p.y, lib.cpBodyGetAngle(self._b)
        ox, oy = -math.sin(angle) * self._half_track, math.cos(angle) * self._half_track
        return self.terrain_at((x - ox, y - oy)), self.terrain_at((x + ox, y + oy))

    def wheel_scales(self) -> tuple[float, float]:
        """Torque scale under the (right, left) wheel: 1 on plain ground, lowest where regions overlap."""
        return tuple(1.0 if region is None else region.torque_scale for region in self.wheel_terrain())
