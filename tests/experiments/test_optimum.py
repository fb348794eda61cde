"""The reference optimum against closed forms on a straight run, and its plans driven in pymunk."""

import dataclasses
import math

import numpy as np
import pytest

pytest.importorskip("casadi")

from pmrobot.env.settings import EnvConfig  # noqa: E402
from pmrobot.experiments.optimum.solve import OptimumSettings, optimum  # noqa: E402
from pmrobot.physics.reference import state_matrices  # noqa: E402
from pmrobot.world.worldfile import load_world_text  # noqa: E402

STRAIGHT = """
name: straight
bounds: [[0, 0], [14, 4]]
start: {position: [1, 2], heading_deg: 0}
target: {position: [12, 2], radius: 0.3}
regions: []
"""
BOUND = 0.016
DT = 0.1


def pulse_weights(world, steps: int, hold: int, horizon: int) -> np.ndarray:
    """Closed form: metres travelled by time horizon*dt per unit torque on both wheels held over each
    block of `hold` steps (v' = a v + 2 b u from rest: ratio * (h - (e^{a(T-s-h)} - e^{a(T-s)}) / -a))."""
    a, b = state_matrices(world.robot)
    a0, ratio = a[0, 0], 2 * b[0, 0] / -a[0, 0]
    T, h = horizon * DT, hold * DT
    starts = np.arange(0, steps, hold) * DT
    return ratio * (h - (np.exp(a0 * (T - starts - h)) - np.exp(a0 * (T - starts))) / -a0)


def least_energy(weights: np.ndarray, distance: float, hold: int) -> float:
    """Closed form of the linear programme: fill the blocks that carry farthest first, at the bound."""
    energy = 0.0
    for w in sorted(weights, reverse=True):
        u = min(BOUND, distance / w)
        energy += 2 * u * hold * DT
        distance -= u * w
        if distance <= 1e-12:
            return energy
    raise AssertionError("the distance cannot be reached")


@pytest.fixture(scope="module")
def straight():
    world = load_world_text(STRAIGHT)
    cfg = EnvConfig(time_limit_s=20.0)
    settings = OptimumSettings(torque_bound=BOUND, arrival_margin_m=0.0, max_intervals=100)
    return world, optimum(world, cfg, settings, objectives=("energy", "hasty"))


def test_fewest_steps_match_the_closed_form(straight):
    world, result = straight
    distance = 11.0 - world.target_radius
    steps = next(k for k in range(1, 400) if BOUND * pulse_weights(world, k, 1, k).sum() >= distance)
    hasty = result["hasty"]
    assert hasty["reached"] and hasty["collisions"] == 0
    assert hasty["time_s"] == pytest.approx(steps * DT, rel=0.005)
    closed = least_energy(pulse_weights(world, steps, 1, steps), distance, 1)
    assert hasty["energy"] == pytest.approx(closed, rel=0.005)


def test_least_energy_matches_the_closed_form(straight):
    world, result = straight
    energy = result["energy"]
    hold, horizon = energy["hold_steps"], 200
    closed = least_energy(pulse_weights(world, horizon, hold, horizon), 11.0 - world.target_radius, hold)
    assert energy["reached"] and energy["collisions"] == 0
    assert energy["energy"] == pytest.approx(closed, rel=0.005)
    assert energy["energy"] < result["hasty"]["energy"]  # pushing early and coasting costs less


def test_pymunk_replays_the_model(straight):
    _, result = straight
    for name in ("energy", "hasty"):
        replayed, model = result[name], result[name]["model"]
        assert replayed["time_s"] == pytest.approx(model["time_s"], rel=0.02)
        assert replayed["energy"] == pytest.approx(model["energy"], rel=0.02)
        assert replayed["replay_agrees"]


def test_an_obstacle_is_driven_round_without_contact():
    text = STRAIGHT.replace("regions: []", "regions:\n  - {name: rock, kind: obstacle, circle: {center: [6.5, 2.1], radius: 0.8}}")
    world = load_world_text(text)
    cfg = EnvConfig(time_limit_s=20.0)
    result = optimum(world, cfg, dataclasses.replace(OptimumSettings(torque_bound=BOUND), max_intervals=60), objectives=("hasty",))
    hasty = result["hasty"]
    assert hasty["reached"] and hasty["collisions"] == 0
    positions = np.array(result["hasty"]["torques"])  # the plan's torques turn: not a straight run
    assert np.abs(positions[:, 0] - positions[:, 1]).max() > 1e-3
    assert hasty["path_length_m"] > 11.0 - world.target_radius + 0.05 and math.isfinite(hasty["time_s"])


def test_electrical_energy_trades_time_against_energy():
    """With the motors' electrical energy, the least-energy plan drives slowly and the least-time plan
    pays for its speed; and no constant torque that arrives in time spends less than the optimum."""
    from pmrobot.experiments.optimum.solve import replay

    world = load_world_text(STRAIGHT)
    cfg = EnvConfig(time_limit_s=20.0, energy_measure="electrical")
    result = optimum(world, cfg, OptimumSettings(torque_bound=BOUND, arrival_margin_m=0.0, max_intervals=60), objectives=("energy", "hasty"))
    least, fastest = result["energy"], result["hasty"]
    assert least["replay_agrees"] and fastest["replay_agrees"]
    assert least["time_s"] > 1.5 * fastest["time_s"] and fastest["energy"] > 1.5 * least["energy"]
    for u in np.linspace(0.005, BOUND, 12):
        constant = replay(world, cfg, np.full((int(20.0 / DT), 2), u))
        if constant["reached"]:
            assert constant["energy"] >= least["energy"] * 0.98, u


def test_a_standby_draw_moves_the_least_energy_off_the_time_limit():
    """With 30 W drawn whenever the robot is on, the least-energy plan on a straight arrives near the
    economical speed, well inside the time limit, and no constant torque that arrives spends less."""
    from pmrobot.experiments.optimum.solve import replay

    world = load_world_text(STRAIGHT)
    cfg = EnvConfig(time_limit_s=30.0, energy_measure="electrical", standby_power=30.0)
    least = optimum(world, cfg, OptimumSettings(torque_bound=BOUND, arrival_margin_m=0.0, max_intervals=30), objectives=("energy",))["energy"]
    assert least["replay_agrees"]
    assert 11.0 / 1.2 < least["time_s"] < 22.0  # the economical 0.77 m/s takes 14 s; the limit is 30 s
    for u in np.linspace(0.004, BOUND, 13):
        constant = replay(world, cfg, np.full((int(30.0 / DT), 2), u))
        if constant["reached"]:
            assert constant["energy"] >= least["energy"] * 0.98, u
