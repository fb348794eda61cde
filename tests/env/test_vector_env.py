"""Vector environments: our own (vector rewards (N, 3)), MO-Gymnasium's, Gymnasium's sync and async
modes through ScalarReward, and a Stable-Baselines3 VecEnv."""

import gymnasium
import numpy as np
import pytest

import pmrobot  # noqa: F401  (registers pmrobot/World-v0)
from pmrobot.env.vector_env import WorldVectorEnv
from pmrobot.env.world_env import WorldEnv
from pmrobot.env.wrappers import DiscreteTorques, ScalarReward

pytestmark = pytest.mark.filterwarnings("ignore:.*reward returned by `step\\(\\)` must be a float")


def test_make_vec_gives_our_vector_env_with_vector_rewards():
    envs = gymnasium.make_vec("pmrobot/World-v0", num_envs=3)
    assert isinstance(envs, WorldVectorEnv)
    obs, info = envs.reset(seed=0)
    assert obs.shape == (3, 14) and envs.observation_space.shape == (3, 14)
    assert envs.action_space.shape == (3, 2) and envs.single_action_space.shape == (2,)
    actions = np.tile([[0.004, -0.002]], (3, 1)).astype(np.float32)
    obs, rewards, terminated, truncated, info = envs.step(actions)
    assert rewards.shape == (3, 3) and rewards.dtype == np.float32
    assert envs.reward_space.shape == (3, 3) and envs.reward_space.contains(rewards)
    assert info["energy"].shape == (3,) and info["_energy"].all()
    single = WorldEnv("paper")
    single.reset(seed=0)
    o, r, *_ = single.step(actions[0])
    np.testing.assert_array_equal(obs[1], o)  # each is the single environment, stepped alone
    np.testing.assert_array_equal(rewards[2], r)
    envs.close()


def test_vector_reset_is_deterministic_and_autoresets_next_step():
    a = WorldVectorEnv(2, "paper", time_limit_s=0.5)
    b = WorldVectorEnv(2, "paper", time_limit_s=0.5)
    rng = np.random.default_rng(3)
    actions = rng.uniform(-0.004, 0.004, size=(8, 2, 2)).astype(np.float32)
    out = []
    for envs in (a, b):
        obs, _ = envs.reset(seed=5)
        rows = [obs]
        for step in actions:
            obs, rewards, terminated, truncated, _ = envs.step(step)
            rows.append(np.concatenate([obs.ravel(), rewards.ravel(), truncated]))
        out.append(rows)
    for x, y in zip(*out):
        np.testing.assert_array_equal(x, y)
    envs = WorldVectorEnv(2, "paper", time_limit_s=0.5)  # 5 steps
    envs.reset(seed=0)
    for _ in range(5):
        _, rewards, _, truncated, _ = envs.step(np.zeros((2, 2), dtype=np.float32))
    assert truncated.all()
    obs, rewards, terminated, truncated, info = envs.step(np.zeros((2, 2), dtype=np.float32))
    assert not truncated.any() and np.all(rewards == 0.0) and np.all(info["time_s"] == 0.0)  # the reset step
    with pytest.raises(ValueError, match="one seed per environment"):
        envs.reset(seed=[1, 2, 3])


def test_gymnasium_sync_and_async_modes_through_scalar_reward():
    for mode in ("sync", "async"):
        envs = gymnasium.make_vec("pmrobot/World-v0", num_envs=2, vectorization_mode=mode, wrappers=[ScalarReward])
        envs.reset(seed=0)
        _, rewards, *_ = envs.step(np.zeros((2, 2), dtype=np.float32))
        assert rewards.shape == (2,) and np.isfinite(rewards).all()
        envs.close()


def test_gymnasium_sync_mode_without_scalar_reward_cannot_store_the_vector():
    """The environment does not guess who calls it: the weighting is the caller's explicit choice
    (`wrappers=[ScalarReward]`), and without it Gymnasium's one float per environment cannot hold
    the reward vector."""
    envs = gymnasium.make_vec("pmrobot/World-v0", num_envs=2, vectorization_mode="sync")
    envs.reset(seed=0)
    with pytest.raises(ValueError):
        envs.step(np.zeros((2, 2), dtype=np.float32))


def test_mo_gymnasium_vector_wrappers_carry_the_reward_vector():
    pytest.importorskip("mo_gymnasium", reason="mo-gymnasium is not installed (pip install -e '.[ecosystem]')")
    from mo_gymnasium.wrappers.vector import MOSyncVectorEnv

    envs = MOSyncVectorEnv([lambda: gymnasium.make("pmrobot/World-v0") for _ in range(3)])
    envs.reset(seed=0)
    _, rewards, *_ = envs.step(np.zeros((3, 2), dtype=np.float32))
    assert rewards.shape == (3, 3)
    envs.close()


def test_stable_baselines3_vec_env_over_discrete_torques():
    pytest.importorskip("stable_baselines3", reason="stable-baselines3 is not installed (pip install -e '.[ecosystem]')")
    from stable_baselines3 import DQN
    from stable_baselines3.common.env_util import make_vec_env

    vec = make_vec_env(lambda: ScalarReward(DiscreteTorques(WorldEnv("paper"))), n_envs=2, seed=0)
    obs = vec.reset()
    assert obs.shape == (2, 14)
    obs, rewards, dones, infos = vec.step(np.array([12, 24]))
    assert rewards.shape == (2,) and infos[0]["vector_reward"].shape == (3,)
    model = DQN("MlpPolicy", vec, learning_starts=50, seed=0, verbose=0)
    model.learn(total_timesteps=120)
    vec.close()
