"""Cost-to-go fields against hand-computed cases, their cache, and the navigation controller."""

import math

import numpy as np
import pytest

from pmrobot.env.controller import PotentialFieldConfig
from pmrobot.env.fields import FieldSettings, NoRoute, cost_fields
from pmrobot.env.rewards import RewardConfig
from pmrobot.env.settings import EnvConfig, needs_fields, time_limit, world_fields
from pmrobot.env.world_env import WorldEnv
from pmrobot.world.worldfile import load_world_text

CORRIDOR = """
name: corridor
bounds: [[0, 0], [10, 2]]
start: {position: [1, 1], heading_deg: 0}
target: {position: [9, 1], radius: 0.3}
regions: [REGIONS]
"""


def corridor(regions: str = ""):
    return load_world_text(CORRIDOR.replace("REGIONS", regions))


def test_straight_corridor_is_the_distance_to_the_target_disc():
    fields = cost_fields(corridor())
    for x in (1.0, 3.3, 5.0, 8.0):
        for name in ("distance", "terrain", "safe"):  # no terrain, no danger: all three agree
            assert fields.value(name, (x, 1.0)) == pytest.approx(9 - 0.3 - x, abs=0.02)
    value, gx, gy = fields.sample("distance", (4.0, 1.0))
    assert gx == pytest.approx(-1.0, abs=0.02) and gy == pytest.approx(0.0, abs=0.02)


def test_terrain_strip_is_priced_at_one_over_its_torque_scale():
    strip = "{name: slush, kind: slippery, torque_scale: 0.5, polygon: [[4, 0], [6, 0], [6, 2], [4, 2]]}"
    fields = cost_fields(corridor(strip))
    assert fields.value("distance", (1, 1)) == pytest.approx(7.7, abs=0.02), "the plain distance ignores terrain"
    assert fields.value("terrain", (1, 1)) == pytest.approx(7.7 + 2 * (1 / 0.5 - 1), abs=0.03)
    assert fields.value("terrain", (7, 1)) == pytest.approx(1.7, abs=0.02), "past the strip, plain ground"


def test_terrain_priced_at_the_wheels_by_hand():
    """terrain_at: wheels prices a node by its wheels, half a track (0.165 m) either side, for the
    worst heading: 2 / (s_right + s_left). Inside a strip both wheels can be in (1/s); within half a
    track outside it one wheel can be (2 / (1 + s)); farther out, plain ground."""
    strip = "{name: slush, kind: slippery, torque_scale: 0.5, polygon: [[4, 0], [6, 0], [6, 2], [4, 2]]}"
    world = corridor(strip)
    wheels = cost_fields(world, FieldSettings(terrain_at="wheels"))
    points = np.array([[2.0, 1.0], [3.9, 1.0], [4.1, 1.0], [5.0, 1.0]])
    np.testing.assert_allclose(wheels._slowness(world, points), [1.0, 2 / 1.5, 2.0, 2.0])
    # crossing it: the strip at 1/0.5 per metre, and a band of half a track on either side at 2/1.5
    band = 2 * 0.165 * (2 / 1.5 - 1)
    # (to within the 5 cm grid: each band's edge falls between two nodes)
    assert wheels.value("terrain", (1, 1)) == pytest.approx(7.7 + 2 * (1 / 0.5 - 1) + band, abs=0.06)
    assert wheels.value("terrain", (1, 1)) - cost_fields(world).value("terrain", (1, 1)) == pytest.approx(band, abs=0.06)


def test_danger_margin_widens_danger_only_by_hand():
    """danger_margin_m: within that distance of a danger region the ground costs danger's price
    (1/0.2); slippery ground is read as drawn. At the wheels, one wheel reaches the widened danger
    when the centre is within half a track (0.165 m) plus the margin."""
    regions = (
        "{name: pit, kind: danger, polygon: [[4, 0], [5, 0], [5, 2], [4, 2]]}, "
        "{name: slush, kind: slippery, torque_scale: 0.5, polygon: [[7, 0], [8, 0], [8, 2], [7, 2]]}"
    )
    world = corridor(regions)
    centre = cost_fields(world, FieldSettings(danger_margin_m=0.1))
    points = np.array([[3.85, 1.0], [3.95, 1.0], [5.05, 1.0], [5.15, 1.0], [6.95, 1.0], [7.05, 1.0]])
    np.testing.assert_allclose(centre._slowness(world, points), [1.0, 5.0, 5.0, 1.0, 1.0, 2.0])
    wheels = cost_fields(world, FieldSettings(terrain_at="wheels", danger_margin_m=0.1))
    points = np.array([[3.7, 1.0], [3.76, 1.0], [4.5, 1.0], [6.9, 1.0]])
    np.testing.assert_allclose(wheels._slowness(world, points), [1.0, 2 / 1.2, 5.0, 2 / 1.5])
    # crossing: the pit is 0.2 m longer on the centre line; the slush is unchanged
    plain = cost_fields(world)
    assert centre.value("terrain", (1, 1)) - plain.value("terrain", (1, 1)) == pytest.approx(0.2 * (5 - 1), abs=0.03)
    assert centre.value("terrain", (6, 1)) == pytest.approx(plain.value("terrain", (6, 1)), abs=1e-9)


def test_safe_adds_the_danger_exposure_by_hand():
    pit = "{name: pit, kind: danger, polygon: [[4, 0], [5, 0], [5, 2], [4, 2]]}"
    fields = cost_fields(corridor(pit), FieldSettings(danger_cost=5.0, danger_length_m=1.0))
    # along the centre line: 1 + 5 e^(-d) per metre outside, 1/0.2 + 5 inside
    before = 3.0 + 5 * (1 - math.exp(-3.0))
    inside = 1.0 * (5 + 5)
    after = 3.7 + 5 * (1 - math.exp(-3.7))
    assert fields.value("safe", (1, 1)) == pytest.approx(before + inside + after, rel=0.01)
    assert fields.value("terrain", (1, 1)) == pytest.approx(7.7 + 1 * (5 - 1), abs=0.03)


def test_wall_with_a_gap_goes_round_the_inflated_corner():
    world = load_world_text(
        """
name: wall
bounds: [[0, 0], [10, 10]]
start: {position: [2, 2], heading_deg: 0}
target: {position: [8, 2], radius: 0.3}
regions:
  - {name: wall, kind: obstacle, polygon: [[4.8, 0], [5.2, 0], [5.2, 6], [4.8, 6]]}
"""
    )
    settings = FieldSettings(margin_m=0.1)
    fields = cost_fields(world, settings)
    rho = world.robot.footprint_radius + settings.margin_m  # the wall's top corners, inflated
    corner = np.array([4.8, 6.0])
    d = math.dist((2, 2), corner)
    tangent = math.sqrt(d * d - rho * rho)
    to_start = np.array([2.0, 2.0]) - corner
    theta = math.acos(to_start @ np.array([0.0, 1.0]) / d)  # from straight up to the start's direction
    arc = rho * (theta - math.acos(rho / d))
    expected = 2 * (tangent + arc) + 0.4 - 0.3  # symmetric: down to the target the same way, minus its radius
    # Fast marching is first order where the front wraps round a masked boundary: 1.1 % long at 5 cm,
    # converging to the hand value as the grid is refined.
    error = fields.value("distance", (2, 2)) - expected
    finer = cost_fields(world, FieldSettings(resolution_m=0.025, margin_m=0.1)).value("distance", (2, 2)) - expected
    assert 0 <= finer < error < 0.012 * expected
    assert not fields.free[fields.grid()[1].searchsorted(3.0), fields.grid()[0].searchsorted(5.0)], "the wall is not free"


def test_no_route_is_one_readable_problem():
    world = load_world_text(
        """
name: fenced
bounds: [[0, 0], [10, 10]]
start: {position: [1, 1], heading_deg: 0}
target: {position: [8, 8], radius: 0.3}
regions:
  - {name: fence, kind: obstacle, polygon: [[6, 6], [10, 6], [10, 6.4], [6.4, 6.4], [6.4, 10], [6, 10]]}
"""
    )
    with pytest.raises(NoRoute) as caught:
        cost_fields(world)
    (problem,) = caught.value.problems
    assert "no route from the start" in problem.message and problem.path == "regions"


def test_fields_are_cached_per_world_and_settings(paper_path):
    from pmrobot.world.worldfile import load_world

    world = load_world(paper_path)
    first = cost_fields(world, FieldSettings())
    assert cost_fields(world, FieldSettings()) is first
    assert cost_fields(world, FieldSettings(resolution_m=0.1)) is not first
    cfg = EnvConfig(rewards=RewardConfig(recipe="aligned", progress="field"))
    assert WorldEnv(world, cfg).fields is WorldEnv(world, cfg).fields, "environments of one world share the fields"
    khatib = EnvConfig(time_limit_s=40.0, controller=PotentialFieldConfig(kind="khatib"), rewards=RewardConfig(recipe="paper"))
    assert not needs_fields(khatib) and WorldEnv(world, khatib).fields is None, "the paper's settings need none"


def test_a_pickled_environment_keeps_its_fields(paper_path):
    import pickle

    env = WorldEnv(paper_path, EnvConfig(rewards=RewardConfig(recipe="aligned")))
    copy = pickle.loads(pickle.dumps(env))
    assert copy.fields.sample("safe", (3.0, 7.0)) == env.fields.sample("safe", (3.0, 7.0))


def run_controller(env: WorldEnv, **reset):
    env.reset(options=reset or None)
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        if terminated or truncated:
            return terminated, info


@pytest.mark.parametrize("start", [None, {"position": (5.7, 4.0), "heading_deg": 0.0}], ids=["start", "inside-the-cup"])
def test_navigation_controller_escapes_the_concave_cup(start):
    from pmrobot.world.worldfile import load_world

    world = load_world("concave")
    navigation = WorldEnv(world, EnvConfig(controller=PotentialFieldConfig(kind="navigation")))
    reached, info = run_controller(navigation, **(start or {}))
    assert reached and info["collisions"] == 0, info
    khatib = WorldEnv(world, EnvConfig(controller=PotentialFieldConfig(kind="khatib")))
    reached, _ = run_controller(khatib, **(start or {}))
    assert not reached, "the Khatib field is trapped in the cup (the case the navigation function is for)"


def test_automatic_time_limit_scales_with_the_world(paper_path):
    from pmrobot.world.worldfile import load_world

    cfg = EnvConfig()
    paper, large = load_world(paper_path), load_world("large")
    assert time_limit(cfg, paper, world_fields(cfg, paper)) == 40.0, "the 40 s floor holds on the paper's map"
    limit = time_limit(cfg, large, world_fields(cfg, large))
    cruise = 94.15 * cfg.controller.forward_torque
    assert limit > 90.0 and limit == pytest.approx(3.5 * world_fields(cfg, large).value("terrain", large.start_position) / cruise, rel=0.01)
    assert time_limit(EnvConfig(time_limit_s=25.0), large, None) == 25.0


def test_behaviour_fields_steer_each_behaviour_down_its_objectives_field(paper_path):
    """With behaviour_fields the controller alone, while the safe behaviour drives, follows the safe
    field round the mud; energy and hasty (and no behaviour) steer down `field` as before."""
    from pmrobot.world.worldfile import load_world

    world = load_world(paper_path)

    def drive(behaviour_fields: bool, driving):
        env = WorldEnv(world, EnvConfig(controller=PotentialFieldConfig(kind="navigation", behaviour_fields=behaviour_fields)))
        env.driving = driving
        env.reset()
        xs, nearest = [], math.inf
        while True:
            _, _, terminated, truncated, info = env.step(np.zeros(2))
            xs.append(info["u_c"])
            nearest = min(nearest, info["danger_distance"])
            if terminated or truncated:
                return terminated, nearest, xs

    reached, plain_nearest, plain = drive(False, "safe")
    assert reached and plain_nearest < 0.2, "the terrain field's route passes the mud"
    reached, safe_nearest, _ = drive(True, "safe")
    assert reached and safe_nearest > 1.0, safe_nearest
    for driving in (None, "energy", "hasty", "weights"):
        assert drive(True, driving)[2] == plain, driving




def test_a_large_world_coarsens_its_fields_to_the_node_limit():
    from pmrobot.env.settings import field_nodes, field_resolution

    big = load_world_text(CORRIDOR_TEMPLATE.format(w=200, h=200))
    cfg = EnvConfig()
    resolution = field_resolution(cfg, big)
    assert resolution == pytest.approx(0.1414, abs=2e-3)
    assert field_nodes(200, 200, resolution) <= cfg.field_max_nodes < field_nodes(200, 200, resolution * 0.99)
    small = load_world_text(CORRIDOR_TEMPLATE.format(w=30, h=20))
    assert field_resolution(cfg, small) == cfg.field_resolution_m  # every shipped world: as set


def test_a_world_in_millimetres_is_refused_before_any_node_is_allocated():
    from pmrobot.env.fields import FieldsTooLarge

    huge = load_world_text(CORRIDOR_TEMPLATE.format(w=3000, h=2000), "huge.yaml")
    with pytest.raises(FieldsTooLarge) as caught:
        world_fields(EnvConfig(), huge)
    (problem,) = caught.value.problems
    assert (problem.file, problem.line, problem.path) == ("huge.yaml", 2, "bounds")
    assert "2.4e+09 cost-to-go nodes" in problem.message and "env.field_max_nodes" in problem.message and "millimetres" in problem.message


def test_a_target_narrower_than_the_grid_still_has_a_field():
    world = load_world_text(CORRIDOR_TEMPLATE.format(w=10, h=4).replace("radius: 0.3", "radius: 1.0e-09"))
    fields = world_fields(EnvConfig(), world)
    assert np.isfinite(fields.value("distance", world.start_position))


CORRIDOR_TEMPLATE = """name: t
bounds: [[0, 0], [{w}, {h}]]
start: {{position: [1, 1], heading_deg: 0}}
target: {{position: [3, 1], radius: 0.3}}
regions: []
"""
