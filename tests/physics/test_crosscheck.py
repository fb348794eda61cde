"""The pymunk robot against the reference model: every scenario within tolerance, and a wrong robot caught."""

import pytest

from pmrobot.physics import crosscheck
from pmrobot.physics.crosscheck import TOLERANCES, report, validate_dynamics
from pmrobot.physics.simulation import Simulation
from pmrobot.world.worldfile import load_world


@pytest.fixture(scope="module")
def results():
    return validate_dynamics(load_world("paper"))


def test_every_scenario_is_within_tolerance(results):
    names = [r.name for r in results]
    for profile in ("straight", "spin", "steps", "sinusoid", "random"):
        for scale in ("1", "0.8", "0.2"):
            assert f"{profile}@{scale}" in names
    assert "boundaries" in names and "terrain:paper" in names
    for r in results:
        assert r.passed, (r.name, r.max_errors)
        assert all(r.max_errors[k] <= TOLERANCES[k] for k in TOLERANCES)


def test_terrain_scenarios_really_cross_terrain(results):
    by_name = {r.name: r for r in results}
    assert by_name["boundaries"].terrain_steps > 50
    assert by_name["boundaries"].split_steps > 5, "wheels cross boundaries at different moments"
    assert by_name["terrain:paper"].terrain_steps > 0


def test_scenarios_move_the_robot(results):
    by_name = {r.name: r for r in results}
    assert abs(by_name["straight@1"].simulated[-1, 0]) > 10
    assert abs(by_name["spin@1"].simulated[-1, 2]) > 50


def test_report_shape(results):
    out = report(results)
    assert out["passed"] is True
    first = out["scenarios"][0]
    assert set(first) >= {"name", "max_errors", "tolerances", "passed"}
    assert set(first["max_errors"]) == {"v", "phi", "phidot", "x", "y"}


def test_a_robot_that_disagrees_with_the_model_fails(monkeypatch):
    original = Simulation.__init__

    def heavier(self, *args, **kwargs):
        original(self, *args, **kwargs)
        self.body.mass *= 1.05  # 5 % heavier in pymunk than in the model
        self.mass *= 1.05

    monkeypatch.setattr(Simulation, "__init__", heavier)
    results = validate_dynamics()
    assert not report(results)["passed"]
    assert not next(r for r in results if r.name == "straight@1").passed


def test_plain_euler_pose_misses_the_tolerance(monkeypatch):
    """Without the exact in-substep pose, pymunk's first-order position update misses by far."""
    import pymunk

    def euler(self, body, h):
        c, s = __import__("math").cos(body.angle), __import__("math").sin(body.angle)
        self._v0 = body.velocity.x * c + body.velocity.y * s
        self._w0 = body.angular_velocity
        pymunk.Body.update_position(body, h)

    monkeypatch.setattr(Simulation, "_update_position", euler)
    result = crosscheck.run_scenario(
        "sinusoid",
        crosscheck._open_world(load_world("paper").robot, 1.0),
        crosscheck.torque_profiles(200, 0.1)["sinusoid"],
        0.1,
        4,
    )
    assert not result.passed
    assert result.max_errors["x"] > 10 * TOLERANCES["x"]  # about 6 cm (README)
