"""Reward terms on hand-computed cases."""

import math

import pytest

from pmrobot.env import rewards as R
from pmrobot.env.rewards import RewardConfig, StepOutcome, aligned_rewards, paper_rewards, reward_vector


def outcome(**kw) -> StepOutcome:
    base = dict(u_r=0.01, u_l=0.01, dt=0.1, target_distance_before=5.0, target_distance=4.9, obstacle_clearance=2.0, danger_distance=3.0, reached=False, collided=False)
    base.update(kw)
    # the straight-line potentials the environment computes for `progress: straight` (no look-ahead)
    for name in ("potential", "safe_potential"):
        base.setdefault(f"{name}_before", base["target_distance_before"])
        base.setdefault(name, base["target_distance"])
    base.setdefault("energy", R.energy(base["u_r"], base["u_l"], base["dt"]))
    return StepOutcome(**base)


def test_energy_is_commanded_torque_seconds():
    assert R.energy(0.01, -0.02, 0.1) == pytest.approx(0.003)


def test_torque_term_readings():
    assert R.torque_reward(0.0, 0.0, "printed") == pytest.approx(4 / 101)
    assert R.torque_reward(0.0, 0.0, "exp100") == pytest.approx(2.0)
    assert R.torque_reward(0.012, 0.012, "exp100") == pytest.approx(4 / (1 + math.exp(2.4)))
    # the printed reading is flat over the sensible range (docs/deviations.md)
    assert R.torque_reward(0.0, 0.0, "printed") - R.torque_reward(0.04, 0.04, "printed") < 0.0032
    assert R.torque_reward(1.0, 1.0, "exp100") == pytest.approx(0.0, abs=1e-80)  # no overflow


def test_overpower_penalty():
    assert R.overpower(0.041, 0.0, 0.04, -10) == -10
    assert R.overpower(0.04, -0.04, 0.04, -10) == 0


def test_obstacle_reward_close_and_far():
    assert R.obstacle_reward(0.1, 0.5, 100, 5, 1) == pytest.approx(-100 * math.exp(-0.5))
    assert R.obstacle_reward(0.6, 0.5, 100, 5, 1) == 1


def test_approach_speed_and_attraction():
    assert R.approach_speed(5.0, 4.9, 0.1) == pytest.approx(1.0)
    assert R.target_attraction(0.0) == 1.0


def test_danger_penalty_inside_is_full_amplitude():
    assert R.danger_penalty(0.0, 100, 5) == -100
    assert R.danger_penalty(0.2, 100, 5) == pytest.approx(-100 * math.exp(-1))


def test_paper_recipe_by_hand():
    cfg = RewardConfig(recipe="paper", energy_term="exp100", obstacle_amplitude=10)
    o = outcome()
    r1, r2, r3 = paper_rewards(cfg, o)
    attraction = math.exp(-4.9)
    assert r1 == pytest.approx(4 / (1 + math.exp(2.0)) + 1 + attraction)
    assert r2 == pytest.approx(4 * (1.0 + attraction) + 1)
    assert r3 == pytest.approx(-100 * math.exp(-15) + 1 + attraction)


def test_paper_rewards_make_arriving_a_loss():
    """Every per-step term is positive away from obstacles and danger: the feasibility finding."""
    cfg = RewardConfig(recipe="paper")
    assert all(r > 0 for r in paper_rewards(cfg, outcome(u_r=0.004, u_l=0.004)))


def test_aligned_recipe_by_hand():
    cfg = RewardConfig(recipe="aligned", reference_speed=1.0, energy_per_metre=0.02, arrival_bonus=10, collision_penalty=5, progress="straight")
    o = outcome(u_r=0.01, u_l=0.01, target_distance_before=5.0, target_distance=4.9, danger_distance=0.5, travelled=0.12)
    step = 1.0 * 0.1
    e, h, s = aligned_rewards(cfg, o)
    assert e == pytest.approx(0.1 / step - (0.002 / 0.02) / step)
    assert h == pytest.approx(1.0 - 1.0)
    assert s == pytest.approx(1.0 - 5.0 * math.exp(-0.5) * 0.12 / step), "exposure per metre of path"
    e2, h2, s2 = aligned_rewards(cfg, outcome(reached=True, collided=True, target_distance=5.0))
    assert (e2 - (-(0.002 / 0.02) / step), h2 + 1, s2) == pytest.approx((5, 5, 5))


def test_aligned_energy_return_is_minus_energy_spent():
    """Progress telescopes: the undiscounted energy return is D0 - E/energy_per_metre (in steps) + bonus."""
    cfg = RewardConfig(recipe="aligned", reference_speed=1.0, energy_per_metre=0.02, progress="straight")
    distances = [3.0, 2.5, 2.2, 1.0, 0.2]
    torques = [(0.01, 0.012), (0.02, 0.0), (0.005, 0.005), (0.03, -0.01)]
    total = sum(
        aligned_rewards(cfg, outcome(u_r=u[0], u_l=u[1], target_distance_before=a, target_distance=b, reached=i == 3))[0]
        for i, (u, a, b) in enumerate(zip(torques, distances, distances[1:]))
    )
    spent = sum(R.energy(*u, 0.1) for u in torques)
    assert total == pytest.approx((3.0 - 0.2 - spent / 0.02) / 0.1 + cfg.arrival_bonus)


def test_reward_vector_is_float32_in_objective_order():
    v = reward_vector(RewardConfig(recipe="paper"), outcome())
    assert v.dtype.name == "float32" and v.shape == (3,)
    assert R.OBJECTIVES == ("energy", "hasty", "safe")


def test_progress_is_the_decrease_of_the_potentials():
    cfg = RewardConfig(recipe="aligned", reference_speed=1.0, energy_per_metre=0.02, progress="field")
    o = outcome(u_r=0.0, u_l=0.0, target_distance_before=5.0, target_distance=5.0, potential_before=9.0, potential=8.0, safe_potential_before=12.0, safe_potential=12.5)
    e, h, s = aligned_rewards(cfg, o)
    assert h == pytest.approx(1.0 / 0.1 - 1.0), "steering so that less mud lies ahead is progress"
    assert s == pytest.approx(-0.5 / 0.1), "safe follows its own potential: towards danger is a loss"


def test_environment_potentials_per_progress_mode(paper_path):
    """The environment hands the rewards the potentials of its `progress` mode."""
    from pmrobot.env.sensors import exposure_ahead, terrain_distance
    from pmrobot.env.settings import EnvConfig
    from pmrobot.env.world_env import WorldEnv

    point = (2.0, 6.0)
    for progress in R.PROGRESS_POTENTIALS:
        env = WorldEnv(paper_path, EnvConfig(rewards=RewardConfig(recipe="aligned", progress=progress)))
        env.reset(options={"position": point, "heading_deg": 0.0})
        world, target = env.world, math.dist(point, env.world.target_position)
        if progress == "field":
            expected = (env.fields.value("terrain", point), env.fields.value("safe", point), 0.0)
        else:
            ahead = exposure_ahead(world, point, 1.0)
            expected = (terrain_distance(world, point) if progress == "terrain" else target, target, ahead)
        assert env._potential[: len(expected)] == pytest.approx(expected, rel=1e-6), progress


def test_terrain_distance_by_hand():
    from pmrobot.env.sensors import terrain_distance
    from pmrobot.world.worldfile import load_world_text

    world = load_world_text(
        "name: t\nbounds: [[0, 0], [10, 10]]\nstart: {position: [1, 5]}\ntarget: {position: [9, 5]}\nregions:\n"
        "  - {name: mud, kind: danger, polygon: [[4, 4], [6, 4], [6, 6], [4, 6]]}\n"
        "  - {name: ice, kind: slippery, circle: {center: [8, 5], radius: 0.5}}\n"
        "  - {name: cup, kind: slippery, polygon: [[2, 4], [3, 4], [3, 6], [2.8, 6], [2.8, 4.2], [2.2, 4.2], [2.2, 6], [2, 6]]}\n"
    )
    # 8 m straight; 2 m of mud cost 5x (+8); 1 m of ice 1.25x (+0.25); the cup's two 0.2 m walls (+0.1)
    assert terrain_distance(world, (1, 5)) == pytest.approx(8 + 8 + 0.25 + 0.1)
    assert terrain_distance(world, (9, 9)) == pytest.approx(4.0), "a line clear of all terrain"


def test_exposure_ahead_by_hand():
    from pmrobot.env.sensors import exposure_ahead
    from pmrobot.world.worldfile import load_world_text

    world = load_world_text(
        "name: t\nbounds: [[0, 0], [10, 10]]\nstart: {position: [1, 5]}\ntarget: {position: [9, 5]}\nregions:\n"
        "  - {name: mud, kind: danger, polygon: [[4, 4], [6, 4], [6, 6], [4, 6]]}\n"
    )
    # along y = 5 from x = 1 to 9: 2 m inside (e^0 = 1) plus twice the integral of e^-s over 0..3 m
    expected = 2.0 + 2 * (1 - math.exp(-3.0))
    assert exposure_ahead(world, (1, 5), 1.0, samples=4000) == pytest.approx(expected, rel=1e-4)
    assert exposure_ahead(world, (1, 5), 1.0) == pytest.approx(expected, rel=0.02)


def test_vectorised_region_distances_equal_the_scalar_ones():
    import numpy as np

    from pmrobot.world.worldfile import load_world

    rng = np.random.default_rng(0)
    points = rng.uniform(-1, 13, size=(500, 2))
    for path in ("paper", "concave", "overlap"):
        for region in load_world(path).regions:
            np.testing.assert_allclose(region.distances(points), [region.distance(tuple(p)) for p in points], atol=1e-12)


def test_polygon_distances_with_nearest_points():
    """`with_nearest` gives `__call__`'s distances, and outside a polygon its point lies on the boundary
    at that distance (as pymunk's query finds it, for the convex ones)."""
    import numpy as np

    from pmrobot.physics.simulation import Simulation
    from pmrobot.world.geometry import PolygonDistances
    from pmrobot.world.worldfile import load_world

    rng = np.random.default_rng(2)
    points = rng.uniform(-1, 11, size=(300, 2))
    sim = Simulation(load_world("paper"))
    for region, pieces in zip(sim.world.regions, sim._shapes_of_region):
        if region.polygon is None:
            continue
        distances, nearest = PolygonDistances(region.polygon).with_nearest(points)
        np.testing.assert_array_equal(distances, region.distances(points))
        for p, d, q in zip(points, distances, nearest):
            if d > 0:
                assert np.hypot(*(p - q)) == pytest.approx(d, abs=1e-12)
                info = pieces[0].point_query(tuple(p))
                assert (info.point.x, info.point.y) == pytest.approx(tuple(q), abs=1e-9)


def test_safe_length_cost_makes_safe_indifferent_to_speed_along_its_field():
    """With safe_length_cost, a step down the safe field (its potential falls by its own price per metre,
    slowness + exposure) earns 0 at any speed; without it, the priced length pays the faster step more."""
    danger, slowness = 0.5, 1.25
    price = slowness + 5.0 * math.exp(-danger)
    for length_cost, expect_zero in ((True, True), (False, False)):
        cfg = RewardConfig(recipe="aligned", reference_speed=1.0, energy_per_metre=0.02, progress="field", safe_length_cost=length_cost)
        per_step = []
        for travelled in (0.05, 0.12):
            o = outcome(danger_distance=danger, travelled=travelled, slowness=slowness, safe_potential_before=10.0, safe_potential=10.0 - price * travelled)
            per_step.append(aligned_rewards(cfg, o)[2])
        if expect_zero:
            assert per_step == pytest.approx([0.0, 0.0], abs=1e-9)
        else:
            assert per_step[1] > per_step[0] > 0.0


def test_the_environment_builds_step_outcomes_in_their_field_order():
    """WorldEnv.step builds StepOutcome positionally (it is hot), each line commented with its field:
    the comments must be StepOutcome's fields in order, so that a field added or moved fails here."""
    import re

    from tests.paths import ROOT

    source = (ROOT / "pmrobot" / "env" / "world_env.py").read_text(encoding="utf-8")
    call = source[source.index("outcome = StepOutcome(") : source.index("reward = reward_vector(")]
    assert tuple(re.findall(r"#\s*(\w+)\n", call)) == R.StepOutcome._fields


def test_the_dwell_cost_prices_standing_in_danger():
    """safe_dwell_cost: a step inside danger costs at least a reference step's exposure; outside, or off, the path's."""
    cfg = RewardConfig(recipe="aligned", reference_speed=1.0, energy_per_metre=0.02, progress="straight", safe_lookahead=False)
    still_in = outcome(danger_distance=0.0, target_distance=5.0, travelled=0.0)
    still_out = outcome(danger_distance=2.0, target_distance=5.0, travelled=0.0)
    assert aligned_rewards(cfg, still_in)[2] == pytest.approx(0.0)  # off: standing in the mud is free
    dwell = RewardConfig(**{**cfg.__dict__, "safe_dwell_cost": True})
    assert aligned_rewards(dwell, still_in)[2] == pytest.approx(-cfg.safe_danger_cost)
    assert aligned_rewards(dwell, still_out)[2] == pytest.approx(0.0)
    moving = outcome(danger_distance=0.0, target_distance=4.8, travelled=0.2)  # twice the reference step: the path's
    assert aligned_rewards(dwell, moving)[2] == pytest.approx(aligned_rewards(cfg, moving)[2])


def test_the_approach_cost_is_the_safe_score_as_a_sum_of_steps(paper_path):
    """safe_approach_cost: over an episode the safe returns with and without it differ by exactly minus
    the cost times (the start's danger distance - the episode's minimum distance from danger), and the
    nearest-approach input is that running minimum."""
    import dataclasses

    import numpy as np

    from pmrobot.env.settings import EnvConfig
    from pmrobot.env.world_env import WorldEnv

    base = EnvConfig(rewards=RewardConfig(recipe="aligned", progress="straight"), time_limit_s=12.0, nearest_input=True)
    returns, nearest = {}, []
    for cost in (0.0, 7.0):
        env = WorldEnv(paper_path, dataclasses.replace(base, rewards=dataclasses.replace(base.rewards, safe_approach_cost=cost)))
        obs, info = env.reset()
        start, least, total = info["danger_distance"], info["danger_distance"], 0.0
        while True:
            obs, reward, terminated, truncated, info = env.step(np.zeros(2))
            least = min(least, info["danger_distance"])
            total += float(reward[2])
            if cost:
                nearest.append((float(obs[-1]), least))
            if terminated or truncated:
                break
        returns[cost] = total
    assert start - least > 1.0, "the drive comes nearer danger than it starts"
    assert returns[7.0] - returns[0.0] == pytest.approx(-7.0 * (start - least), rel=1e-4)
    assert all(o == pytest.approx(m, abs=1e-6) for o, m in nearest)
