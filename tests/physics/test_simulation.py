"""The pymunk simulation: analytic cases, terrain under each wheel, collisions."""

import math
import pickle

import numpy as np
import pytest

from pmrobot.physics import simulation
from pmrobot.physics.reference import steady_speed
from pmrobot.physics.simulation import COLLISION_SLOP, Simulation, convex_pieces
from pmrobot.world.worldfile import RobotParams, load_world, load_world_text

OPEN = """
name: open
bounds: [[-50, -50], [50, 50]]
start: {position: [0, 0], heading_deg: 0}
target: {position: [40, 40]}
"""


def open_sim(**kw) -> Simulation:
    return Simulation(load_world_text(OPEN), **kw)


def test_straight_line_reaches_the_steady_speed():
    sim = open_sim()
    for _ in range(100):  # 10 s, 15 time constants
        sim.step(0.01, 0.01)
    assert sim.speed == pytest.approx(steady_speed(RobotParams(), 0.01, 0.01)[0], rel=1e-5)
    assert abs(sim.position[1]) < 1e-9 and abs(sim.heading) < 1e-12


def test_spin_in_place_stays_put():
    sim = open_sim()
    for _ in range(50):
        sim.step(0.01, -0.01)
    assert math.dist(sim.position, (0, 0)) < 1e-9
    assert sim.yaw_rate == pytest.approx(steady_speed(RobotParams(), 0.01, -0.01)[1], rel=1e-3)
    assert sim.heading > 2 * math.pi, "the heading is not wrapped"


def test_no_lateral_slip_while_turning():
    sim = open_sim()
    for _ in range(40):
        sim.step(0.015, 0.005)
        vx, vy = sim.velocity
        lateral = -vx * math.sin(sim.heading) + vy * math.cos(sim.heading)
        assert abs(lateral) < 1e-12


def test_collision_slop_is_in_metres():
    assert open_sim().space.collision_slop == COLLISION_SLOP <= 0.01


OVERLAP = """
name: terrain
bounds: [[-10, -10], [10, 10]]
start: {position: [0, 0]}
target: {position: [9, 9]}
regions:
  - {name: ice, kind: slippery, polygon: [[-5, -5], [5, -5], [5, 5], [-5, 5]]}
  - {name: bog, kind: danger, circle: {center: [3, 0], radius: 1}}
  - {name: slush, kind: slippery, torque_scale: 0.5, polygon: [[-5, -5], [-1, -5], [-1, 5], [-5, 5]]}
"""


def test_terrain_is_read_under_each_wheel_and_overlaps_take_the_lowest_scale():
    sim = Simulation(load_world_text(OVERLAP))
    assert sim.wheel_scales() == (0.8, 0.8)
    sim.reset(position=(3, 0))
    assert sim.wheel_scales() == (0.2, 0.2), "ice over the bog counts as bog"
    sim.reset(position=(-3, 0))
    assert sim.wheel_scales() == (0.5, 0.5)
    sim.reset(position=(7, 0))
    assert sim.wheel_scales() == (1.0, 1.0)
    # Facing +y astride the ice's edge x = 5: the right wheel is off the ice, the left on it.
    sim.reset(position=(5.0, 0.0), heading=math.pi / 2)
    right, left = sim.wheel_points()
    assert right[0] > 5 > left[0]
    assert sim.wheel_scales() == (1.0, 0.8)


def test_one_wheel_on_ice_turns_the_robot_towards_it():
    sim = Simulation(load_world_text(OVERLAP))
    sim.reset(position=(5.0, -8.0), heading=math.pi / 2)  # left wheel on ice at x < 5 once y > -5
    headings = []
    for _ in range(60):
        sim.step(0.01, 0.01)
        headings.append(sim.heading)
    assert headings[-1] > math.pi / 2 + 0.01, "less push on the left: the robot turns left, onto the ice"


def test_concave_obstacles_are_not_filled_in():
    world = load_world("concave")
    cup = world.regions[0]
    pieces = convex_pieces(cup.polygon)
    assert len(pieces) > 1
    area = sum(
        abs(0.5 * sum(p[i][0] * p[(i + 1) % len(p)][1] - p[(i + 1) % len(p)][0] * p[i][1] for i in range(len(p)))) for p in pieces
    )
    assert area == pytest.approx(2 * 4 - 1.2 * 2.4, rel=1e-9), "pieces cover the U exactly, not its hull"
    sim = Simulation(world)
    sim.reset(position=(5.6, 4.0), heading=0.0)  # inside the cup's mouth: free space
    for _ in range(5):
        sim.step(0.0, 0.0)
    assert sim.collisions == 0 and math.dist(sim.position, (5.6, 4.0)) < 1e-9


WALL = """
name: wall
bounds: [[0, 0], [30, 4]]
start: {position: [2, 2]}
target: {position: [29, 2]}
regions:
  - {name: plank, kind: obstacle, polygon: [[20, 0.5], [20.1, 0.5], [20.1, 3.5], [20, 3.5]]}
"""


@pytest.mark.parametrize("speed", [1.0, 2.5, 4.0])
def test_obstacle_stops_the_robot_without_tunnelling_or_bouncing(speed):
    sim = Simulation(load_world_text(WALL))
    radius = sim.world.robot.footprint_radius
    u = speed / steady_speed(RobotParams(), 1.0, 1.0)[0]  # torque that keeps this speed
    sim.reset(position=(16.0, 2.0), heading=0.0, speed=speed)
    xs, vs = [], []
    for _ in range(40):
        sim.step(u, u)
        xs.append(sim.position[0])
        vs.append(sim.speed)
    assert sim.collisions >= 1
    assert max(xs) < 20.0, "the centre never reaches the plank: no tunnelling"
    assert xs[-1] == pytest.approx(20.0 - radius, abs=0.02), "pressed against the plank"
    assert min(vs) > -0.05, "no bounce-back launch"


def test_wall_stops_the_robot_at_the_bounds():
    sim = Simulation(load_world_text(WALL))
    sim.reset(position=(2.0, 2.0), heading=math.pi, speed=4.0)
    for _ in range(30):
        sim.step(0.0425, 0.0425)
    assert sim.position[0] == pytest.approx(sim.world.robot.footprint_radius, abs=0.02)


def test_same_inputs_same_trajectory():
    def run():
        sim = Simulation(load_world("paper"))
        rng = np.random.default_rng(3)
        for u in rng.uniform(-0.01, 0.03, size=(200, 2)):
            sim.step(*u)
        return sim.state()

    np.testing.assert_array_equal(run(), run())


class _CountingSteps:
    """Chipmunk's C functions, with the calls of cpSpaceStep counted."""

    def __init__(self, lib, counted: list):
        self._lib, self._counted = lib, counted

    def __getattr__(self, name):
        return getattr(self._lib, name)

    def cpSpaceStep(self, space, h):
        self._counted.append(h)
        return self._lib.cpSpaceStep(space, h)


@pytest.mark.parametrize("speed", [1.0, 4.0])
def test_adaptive_substeps_equal_fixed_substeps(speed):
    """One pymunk step far from solids, `substeps` near them: the same trajectory as always
    substepping, through free driving, terrain and a contact with the plank."""
    u = speed / steady_speed(RobotParams(), 1.0, 1.0)[0]
    rng = np.random.default_rng(5)
    torques = u * (1 + rng.uniform(-0.3, 0.3, size=(80, 2)))
    states, steps = [], []
    for adaptive in (True, False):
        sim = Simulation(load_world_text(WALL), adaptive=adaptive)
        sim.reset(position=(14.0, 2.0), heading=0.05, speed=speed)
        counted = []
        with pytest.MonkeyPatch.context() as patch:  # the simulation steps pymunk through Chipmunk's C function: count those calls
            patch.setattr(simulation, "lib", _CountingSteps(simulation.lib, counted))
            states.append(np.array([(sim.step(*tq), sim.state())[1] for tq in torques]))
        steps.append(len(counted))
        assert sim.collisions >= 1
    np.testing.assert_allclose(states[0], states[1], rtol=0, atol=1e-9)
    assert steps[0] < steps[1] == 4 * len(torques), "far from the plank a control step is one pymunk step"


def random_points(sim: Simulation, count: int, seed: int) -> list[tuple[float, float]]:
    """Uniform points within the world's bounds, as plain float pairs."""
    (x0, y0), (x1, y1) = sim.world.bounds
    return [(float(x), float(y)) for x, y in np.random.default_rng(seed).uniform((x0, y0), (x1, y1), size=(count, 2))]


@pytest.mark.parametrize("name", ["paper", "concave", "overlap"])
def test_region_distances_equal_pymunks_public_point_query(name):
    """The raw C query `region_distances` uses returns what pymunk's `Shape.point_query` returns."""
    sim = Simulation(load_world(name))
    for point in random_points(sim, 300, seed=0):
        for (d, nearest), pieces in zip(sim.region_distances(point), sim._shapes_of_region):
            best = min((shape.point_query(point) for shape in pieces), key=lambda info: info.distance)
            assert d == max(0.0, best.distance)
            assert nearest == (best.point.x, best.point.y)


@pytest.mark.parametrize("name", ["paper", "overlap"])
def test_terrain_at_equals_pymunks_space_query(name):
    sim = Simulation(load_world(name))
    for point in random_points(sim, 500, seed=1):
        hits = sim.space.point_query(point, 0.0, sim._terrain_query)
        expected = min((hit.shape.region.torque_scale for hit in hits), default=None)
        found = sim.terrain_at(point)
        assert (None if found is None else found.torque_scale) == expected


@pytest.mark.parametrize("name", ["paper", "concave", "overlap", "many"])
def test_ray_distances_equal_pymunks_public_segment_query(name):
    """The beams' raw C queries (C structs filled in place, alpha read without a NULL test) return
    what pymunk's `Space.segment_query_first` returns, hits and misses, from robots in and out of danger."""
    sim = Simulation(load_world(name))
    rng = np.random.default_rng(2)
    reach, checked = 4.0, 0
    for point in random_points(sim, 60, seed=3):
        sim.body.position = point
        angles = rng.uniform(-np.pi, np.pi, 16).tolist()
        solids, dangers = sim.ray_distances(angles, reach)
        for angle, solid, danger in zip(angles, solids, dangers):
            end = (point[0] + reach * math.cos(angle), point[1] + reach * math.sin(angle))
            for got, query in ((solid, sim._solid_query), (danger, sim._danger_query)):
                hit = sim.space.segment_query_first(point, end, 0.0, query)
                assert got == (reach if hit is None else hit.alpha * reach)
                checked += hit is not None
    assert checked > 500, "the rays must hit something often enough to test the hits"


def test_a_pickled_simulation_queries_as_the_original():
    """The C structs the queries fill are rebuilt on unpickling: the copy reads what the original reads."""
    sim = Simulation(load_world("paper"))
    for _ in range(30):
        sim.step(0.01, 0.012)
    copy = pickle.loads(pickle.dumps(sim))
    point = sim.position
    assert copy.position == point
    assert copy.region_distances(point) == sim.region_distances(point)
    assert copy.ray_distances([0.0, 1.0, 2.0], 5.0) == sim.ray_distances([0.0, 1.0, 2.0], 5.0)
    assert copy.wheel_terrain() == sim.wheel_terrain()
    copy.step(0.01, 0.0), sim.step(0.01, 0.0)
    assert copy.state().tolist() == sim.state().tolist()


def test_pymunks_private_api_is_checked_at_import():
    """A pymunk without the C functions or handles the simulation calls is one clear ImportError."""
    import pymunk

    from pmrobot.physics import chipmunk

    chipmunk.check(chipmunk.lib, {"Body._body": True})  # the installed pymunk has everything
    with pytest.raises(ImportError) as caught:
        chipmunk.check(object(), {"Body._body": False})
    message = str(caught.value)
    assert f"pymunk {pymunk.version}" in message and "cpBodyGetAngle" in message and "Body._body" in message
    assert "pip install 'pymunk>=7.4,<7.5'" in message
