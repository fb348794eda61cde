"""The Gymnasium environment: its contract, spaces, episode end, and the potential field alone."""

import math
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pmrobot  # noqa: F401  (registers pmrobot/World-v0)
from pmrobot.env.sensors import OBSERVATION_NAMES
from pmrobot.env.settings import EnvConfig
from pmrobot.env.world_env import WorldEnv


def test_check_env_passes():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*reward returned by `step\\(\\)` must be a float.*")
        check_env(WorldEnv("paper"))


@pytest.mark.filterwarnings("ignore:.*reward returned by")
def test_registered_with_gymnasium():
    env = gymnasium.make("pmrobot/World-v0", world="paper")
    obs, info = env.reset(seed=0)
    assert obs.shape == (14,) and len(OBSERVATION_NAMES) == 14
    obs, reward, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
    assert reward.dtype == np.float32 and reward.shape == (3,)
    assert env.unwrapped.reward_space.contains(reward)
    assert env.unwrapped.reward_dim == 3


def test_observation_in_paper_order():
    env = WorldEnv("paper")
    obs, _ = env.reset()
    assert obs[0] == pytest.approx(math.dist((1, 1), (9, 9)), rel=1e-6)
    assert obs[1] == pytest.approx(0.0, abs=1e-6), "the start heading points at the target"
    assert (obs[8], obs[9]) == (1.0, 1.0)
    assert obs[12] == pytest.approx(math.pi / 4)
    assert obs[2] == pytest.approx(math.dist((1, 1), (3.5, 2.2)), rel=1e-6), "distance to the rock's nearest corner"
    assert env.observation_space.contains(obs)


def test_action_is_clipped_and_added_to_the_controller():
    env = WorldEnv("paper")
    env.reset()
    u_c = env.controller_torques()
    _, _, _, _, info = env.step(np.array([1.0, -1.0]))
    assert info["u"] == pytest.approx((u_c[0] + 0.004, u_c[1] - 0.004))
    assert info["energy"] == pytest.approx((abs(info["u"][0]) + abs(info["u"][1])) * 0.1)


def test_potential_field_alone_reaches_the_paper_target():
    env = WorldEnv("paper")
    env.reset()
    for _ in range(400):
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert info["target_distance"] <= 0.3 and info["collisions"] == 0


def test_truncated_at_the_time_limit():
    env = WorldEnv("paper", EnvConfig(time_limit_s=1.0))
    env.reset()
    ends = [env.step(np.zeros(2))[2:4] for _ in range(10)]
    assert ends[-1] == (False, True) and all(e == (False, False) for e in ends[:-1])


def test_the_time_input_counts_down_and_the_timeout_is_priced():
    """`time_input` adds the fraction of the time limit left (after the danger inputs, before the field
    bearings); `timeout_penalty` is subtracted from every objective on the step the limit ends."""
    from pmrobot.env.rewards import RewardConfig

    def run(**kw):
        env = WorldEnv("paper", EnvConfig(time_limit_s=1.0, danger_inputs=True, field_inputs=True, **kw))
        obs, _ = env.reset(seed=0)
        steps = [env.step(np.zeros(2)) for _ in range(10)]
        return env, obs, steps

    env, obs, steps = run(time_input=True, rewards=RewardConfig(recipe="aligned", timeout_penalty=7.0))
    assert env.observation_space.shape == (19,) and env.observation_space.contains(obs)
    assert [round(float(o[16]), 6) for o, *_ in steps] == [round(0.9 - 0.1 * k, 6) for k in range(10)]
    assert obs[16] == 1.0 and steps[-1][3]
    _, plain, plain_steps = run(rewards=RewardConfig(recipe="aligned"))
    assert plain.shape == (18,)
    assert np.allclose(steps[-1][1], plain_steps[-1][1] - 7.0) and np.allclose(steps[-2][1], plain_steps[-2][1])


def test_terrain_and_danger_in_info():
    env = WorldEnv("paper")
    env.reset(options={"position": (6.5, 6.5), "heading_deg": 45})
    _, _, _, _, info = env.step(np.zeros(2))
    assert info["terrain"] == ("mud", "mud") and info["wheel_scales"] == (0.2, 0.2)
    assert info["danger_distance"] == 0.0


def test_same_actions_same_rollout():
    def rollout(env, steps=30):
        rng = np.random.default_rng(0)
        return [env.step(rng.uniform(-0.004, 0.004, 2))[:2] for _ in range(steps)]

    a, b = WorldEnv("paper"), WorldEnv("paper")
    a.reset(seed=1)
    b.reset(seed=1)
    for (oa, ra), (ob, rb) in zip(rollout(a), rollout(b)):
        np.testing.assert_array_equal(oa, ob)
        np.testing.assert_array_equal(ra, rb)


def test_the_docstring_spec_states_the_defaults():
    """WorldEnv's docstring is the spec: its numbers are the settings' defaults, read into it."""
    from pmrobot.env.rewards import RewardConfig

    doc, r = WorldEnv.__doc__, RewardConfig()
    assert f"{r.safe_danger_cost:g} e^(-d_danger / {r.safe_danger_length_m:g} m)" in doc
    assert f"-{r.danger_amplitude:g} e^(-{r.danger_decay:g} d_danger)" in doc
    assert f"({EnvConfig().qnet_torque_bound:g} by default)" in doc and "{" not in doc.replace('{"start"', "")


def test_an_episode_of_too_many_steps_is_refused_with_the_keys_to_change():
    from pmrobot.env.world_env import EpisodeTooLong

    with pytest.raises(EpisodeTooLong, match=r"4,000,000 steps \(limit 200,000.*env.time_limit_s lower or env.dt higher"):
        WorldEnv("paper", EnvConfig(dt=0.001, time_limit_s=4000.0))


def test_the_environment_reports_how_far_inside_danger_the_robot_is():
    """crossing's danger is the square [6, 8] x [3.5, 5.5]: inside it the depth is the distance to its
    nearest edge, by hand; outside it is 0."""
    env = WorldEnv("crossing")
    for (x, y), depth in (((7.0, 4.5), 1.0), ((6.2, 5.0), 0.2), ((7.5, 3.8), 0.3)):
        _, info = env.reset(options={"start": (x, y, 0.0)})
        assert info["danger_distance"] == 0.0
        assert info["danger_depth"] == pytest.approx(depth)
    _, info = env.reset()
    assert info["danger_distance"] > 0.0 and info["danger_depth"] == 0.0

