"""The reference model on cases worked out by hand (docs/physics.md scale checks)."""

import math

import numpy as np
import pytest

from pmrobot.physics.reference import ReferenceModel, expm, state_matrices, steady_speed
from pmrobot.world.worldfile import RobotParams

P = RobotParams()


def test_steady_speed_straight_is_94_u():
    v, w = steady_speed(P, 0.01, 0.01)
    assert v == pytest.approx(0.9395, abs=1e-4)
    assert w == pytest.approx(0.0, abs=1e-12)


def test_steady_spin_rate_is_569_u():
    v, w = steady_speed(P, 0.01, -0.01)
    assert v == pytest.approx(0.0, abs=1e-12)
    assert w == pytest.approx(5.694, abs=1e-3)


def test_right_wheel_faster_turns_counter_clockwise():
    a, b = state_matrices(P)
    assert b[0, 0] > 0 and b[0, 1] > 0, "forward torque speeds the robot up"
    assert b[2, 0] > 0 > b[2, 1], "u_r > u_l turns counter-clockwise"


def test_speed_time_constant_is_two_thirds_of_a_second():
    a, _ = state_matrices(P)
    assert -1 / a[0, 0] == pytest.approx(0.6747, abs=1e-4)  # docs/physics.md: "0.67 s"


def test_expm_matches_eigendecomposition():
    a, b = state_matrices(P)
    aug = np.zeros((5, 5))
    aug[:3, :3], aug[:3, 3:] = a, b
    m = aug * 0.37 + np.diag([0.1, -0.2, 0.3, 0.05, -0.04])  # make it diagonalisable
    vals, vecs = np.linalg.eig(m)
    expected = (vecs @ np.diag(np.exp(vals)) @ np.linalg.inv(vecs)).real
    np.testing.assert_allclose(expm(m), expected, rtol=1e-10, atol=1e-12)


def test_straight_run_follows_the_exponential_and_the_heading():
    model = ReferenceModel(P, 0.1)
    heading = math.radians(30)
    states = model.rollout(np.array([0.0, 0.0, heading, 0.0, 0.0]), np.tile([0.01, 0.01], (50, 1)))
    a, _ = state_matrices(P)
    v_ss = steady_speed(P, 0.01, 0.01)[0]
    t = 5.0
    v = v_ss * (1 - math.exp(a[0, 0] * t))
    distance = v_ss * (t - (1 - math.exp(a[0, 0] * t)) / -a[0, 0])
    x, y, phi, v_end, w_end = states[-1]
    assert v_end == pytest.approx(v, rel=1e-12)
    assert phi == pytest.approx(heading, abs=1e-15) and w_end == pytest.approx(0.0, abs=1e-15)
    assert x == pytest.approx(distance * math.cos(heading), rel=1e-10)
    assert y == pytest.approx(distance * math.sin(heading), rel=1e-10)


def test_spin_in_place_keeps_position():
    model = ReferenceModel(P, 0.1)
    states = model.rollout(np.zeros(5), np.tile([0.01, -0.01], (100, 1)))
    assert np.abs(states[:, :2]).max() < 1e-12
    assert states[-1, 4] == pytest.approx(steady_speed(P, 0.01, -0.01)[1], rel=1e-4)


def test_terrain_scale_scales_the_input():
    model = ReferenceModel(P, 0.1)
    full = model.rollout(np.zeros(5), np.tile([0.01, 0.01], (30, 1)))
    slippery = model.rollout(np.zeros(5), np.tile([0.01, 0.01], (30, 1)), np.full((30, 2), 0.8))
    np.testing.assert_allclose(slippery[:, 3], 0.8 * full[:, 3], rtol=1e-12)
    one_wheel = model.rollout(np.zeros(5), np.tile([0.01, 0.01], (30, 1)), np.tile([1.0, 0.2], (30, 1)))
    assert one_wheel[-1, 4] > 0, "the wheel on good ground pushes harder: the robot turns away from it"


def test_zero_order_hold_matches_fine_integration():
    model = ReferenceModel(P, 0.1)
    a, b = state_matrices(P)
    u = np.array([0.02, 0.005])
    state = np.array([0.0, 0.0, 0.3, 0.2, -0.5])
    exact = model.step(state, u)

    # RK4 with a tiny step on the full nonlinear pose equations
    def f(s):
        x, y, phi, v, w = s
        dv, dphi, dw = a @ np.array([v, phi, w]) + b @ u
        return np.array([v * math.cos(phi), v * math.sin(phi), dphi, dv, dw])

    s, h = state.copy(), 1e-4
    for _ in range(1000):
        k1 = f(s)
        k2 = f(s + h / 2 * k1)
        k3 = f(s + h / 2 * k2)
        k4 = f(s + h * k3)  # noqa: E702
        s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    np.testing.assert_allclose(exact, s, rtol=1e-9, atol=1e-12)
