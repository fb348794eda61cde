"""Part of the ecosystem: the MO-Gymnasium contract, the discrete-action and scalarising wrappers,
and a Stable-Baselines3 DQN run from the README. Tests that need an optional library skip, with
the reason shown in pytest's summary, when it is not installed."""

import pickle
import re
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.utils.env_match import check_environments_match

import pmrobot  # noqa: F401  (registers pmrobot/World-v0)
from pmrobot.env.controller import PotentialFieldConfig
from pmrobot.env.settings import EnvConfig
from pmrobot.env.world_env import WorldEnv
from pmrobot.env.wrappers import DiscreteTorques, ScalarReward
from pmrobot.learn.learner import Learner
from pmrobot.learn.learner_config import LearnerConfig
from pmrobot.world.worldfile import load_world_text
from tests.paths import ROOT

PAPER = str(ROOT / "worlds" / "paper.yaml")
WALL = """
name: wall
bounds: [[0, 0], [30, 4]]
start: {position: [16, 2]}
target: {position: [29, 2]}
regions:
  - {name: plank, kind: obstacle, polygon: [[20, 0.5], [20.1, 0.5], [20.1, 3.5], [20, 3.5]]}
  - {name: mud, kind: slippery, polygon: [[17, 0], [18, 0], [18, 4], [17, 4]]}
"""


def _rollout(env, actions):
    out = []
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs, reward, terminated, truncated, info["collisions"]))
    return out


def _same(a, b) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x[0], y[0])
        np.testing.assert_array_equal(x[1], y[1])
        assert x[2:] == y[2:]


def test_a_pickled_environment_continues_identically():
    env = WorldEnv(PAPER)
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    _rollout(env, [rng.uniform(-0.004, 0.004, 2) for _ in range(60)])
    copy = pickle.loads(pickle.dumps(env))
    actions = [rng.uniform(-0.004, 0.004, 2) for _ in range(80)]
    _same(_rollout(env, actions), _rollout(copy, actions))


def test_a_pickled_environment_in_contact_continues_within_a_millimetre():
    """pymunk does not expose (or pickle) the contact solver's bias velocity, so a copy taken while
    the robot presses against an obstacle continues from a state that differs in that one hidden
    term: the same contacts, positions within a millimetre."""
    env = WorldEnv(load_world_text(WALL), EnvConfig(controller=PotentialFieldConfig(repulsion_gain=0.0, walls=False)))
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    _rollout(env, [rng.uniform(-0.004, 0.004, 2) for _ in range(60)])
    assert env.sim.collisions >= 1, "the robot is against the plank when pickled"
    copy = pickle.loads(pickle.dumps(env))
    actions = [rng.uniform(-0.004, 0.004, 2) for _ in range(80)]
    a, b = _rollout(env, actions), _rollout(copy, actions)
    assert [x[2:] for x in a] == [y[2:] for y in b]
    np.testing.assert_allclose([x[0][8:10] for x in a], [y[0][8:10] for y in b], atol=1e-3)


def test_same_seed_same_rollouts():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*reward returned by `step\\(\\)` must be a float.*")
        check_environments_match(WorldEnv(PAPER), WorldEnv(PAPER), num_steps=300, seed=7)


def test_vector_reward_is_float32_inside_reward_space_at_every_step():
    env = WorldEnv(PAPER)
    env.reset(seed=0)
    rng = np.random.default_rng(1)
    for _ in range(400):
        _, reward, terminated, truncated, _ = env.step(rng.uniform(-0.004, 0.004, 2))
        assert reward.dtype == np.float32 and reward.shape == (env.reward_dim,)
        assert env.reward_space.contains(reward)
        if terminated or truncated:
            env.reset()


def test_discrete_torques_is_the_q_nets_grid():
    env = DiscreteTorques(WorldEnv(PAPER), size=5)
    assert env.action_space == gymnasium.spaces.Discrete(25)
    learner = Learner(LearnerConfig(grid_size=5), 0.004, np.zeros(14), np.ones(14), 3)
    np.testing.assert_allclose(env.grid, learner.grid, rtol=1e-6)
    assert env.grid.dtype == np.float32 and env.unwrapped.action_space.contains(env.grid[24])
    env.reset()
    _, _, _, _, info = env.step(24)  # (u_qr, u_ql) = (+bound, +bound)
    np.testing.assert_allclose(np.subtract(info["u"], info["u_c"]), [0.004, 0.004], rtol=1e-6)


@pytest.mark.filterwarnings("ignore:.*different from the unwrapped version")
def test_scalar_reward_is_the_weighted_sum_and_passes_check_env():
    env = ScalarReward(DiscreteTorques(WorldEnv(PAPER)), weights=[0.5, 1.0, 2.0])
    check_env(env)
    env.reset()
    _, reward, _, _, info = env.step(12)
    assert isinstance(reward, float)
    assert reward == pytest.approx(float(np.dot([0.5, 1.0, 2.0], info["vector_reward"])))
    with pytest.raises(ValueError, match="3 entries"):
        ScalarReward(WorldEnv(PAPER), weights=[1, 2])


@pytest.mark.filterwarnings("ignore:.*reward returned by `step\\(\\)` must be a float")
def test_mo_gymnasium_checks_and_wrappers():
    """MO-Gymnasium's own per-environment checks (its tests/test_envs.py: the environment checker,
    reward bounds, pickling, a same-seed rollout through LinearReward) and its wrappers.

    `check_env` runs on the unwrapped environment: LinearReward puts one and the same weight array
    into every step's info, which Gymnasium 1.x's data-reuse check rejects for any environment."""
    mo_gym = pytest.importorskip("mo_gymnasium", reason="mo-gymnasium is not installed (pip install -e '.[ecosystem]')")
    from gymnasium.utils.env_checker import data_equivalence

    env = mo_gym.make("pmrobot/World-v0", world=PAPER)  # through the passive environment checker
    env.reset(seed=0)
    env.step(env.action_space.sample())
    check_env(env.unwrapped)
    assert env.unwrapped.reward_dim == 3 and env.unwrapped.reward_space.shape == (3,)
    env.action_space.seed(0)
    for _ in range(50):
        _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        assert env.unwrapped.reward_space.contains(reward)
        if terminated or truncated:
            env.reset()
    linear = mo_gym.wrappers.LinearReward(env, weight=np.array([1.0, 0.5, 0.25], dtype=np.float32))
    copy = pickle.loads(pickle.dumps(linear))
    assert data_equivalence(linear.reset(seed=1), copy.reset(seed=1))
    action = linear.action_space.sample()
    assert data_equivalence(linear.step(action), copy.step(action))
    twin = mo_gym.wrappers.LinearReward(mo_gym.make("pmrobot/World-v0", world=PAPER), weight=np.array([1.0, 0.5, 0.25], dtype=np.float32))
    linear.reset(seed=0), twin.reset(seed=0)
    linear.action_space.seed(0)
    for _ in range(50):
        action = linear.action_space.sample()
        a, b = linear.step(action), twin.step(action)
        np.testing.assert_array_equal(a[0], b[0])
        assert a[1:4] == b[1:4]
        if a[2] or a[3]:
            linear.reset(seed=0), twin.reset(seed=0)

    recorded = mo_gym.wrappers.MORecordEpisodeStatistics(mo_gym.make("pmrobot/World-v0", world=PAPER), gamma=0.9)
    recorded.reset(seed=0)
    total, info, done = np.zeros(3), {}, False
    while not done:
        _, reward, terminated, truncated, info = recorded.step(np.zeros(2, dtype=np.float32))
        total += reward
        done = terminated or truncated
    assert info["episode"]["r"].shape == (3,)
    np.testing.assert_allclose(info["episode"]["r"], total, rtol=1e-5)


def _readme_snippet(marker: str, doc: str = "README.md") -> str:
    text = (ROOT / doc).read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    found = [b for b in blocks if marker in b]
    assert len(found) == 1, f"one {doc} python block with {marker!r}"
    return found[0]


def test_ecosystem_docs_stable_baselines3_snippet_runs_as_printed(monkeypatch):
    pytest.importorskip("stable_baselines3", reason="stable-baselines3 is not installed (pip install -e '.[ecosystem]')")
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(compile(_readme_snippet('DiscreteTorques(WorldEnv("paper")', "docs/ecosystem.md"), "docs/ecosystem.md", "exec"), namespace)
    assert namespace["env"].action_space.n == 25


@pytest.mark.filterwarnings("ignore:.*reward returned by `step\\(\\)` must be a float")
def test_ecosystem_docs_dqn_on_random_tasks_snippet_runs_as_printed(monkeypatch):
    pytest.importorskip("stable_baselines3", reason="stable-baselines3 is not installed (pip install -e '.[ecosystem]')")
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(compile(_readme_snippet("held_out_tasks(4", "docs/ecosystem.md"), "docs/ecosystem.md", "exec"), namespace)
    assert len(namespace["arrived"]) == 4
    base = namespace["base"].unwrapped
    assert base.observation_space.shape == (14 - 2 + 16,) and base.task_set is not None


@pytest.mark.filterwarnings("ignore:.*reward returned by `step\\(\\)` must be a float")
def test_readme_mo_gymnasium_snippet_runs_as_printed(monkeypatch):
    pytest.importorskip("mo_gymnasium", reason="mo-gymnasium is not installed (pip install -e '.[ecosystem]')")
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(compile(_readme_snippet("import mo_gymnasium as mo_gym"), "README.md", "exec"), namespace)
    namespace["env"].reset(seed=0)
    _, reward, _, _, info = namespace["env"].step(np.zeros(2, dtype=np.float32))
    assert reward == pytest.approx(float(info["vector_reward"].sum()))


@pytest.mark.filterwarnings("ignore:.*reward returned by `step\\(\\)` must be a float")
def test_readme_render_snippet_runs_as_printed_from_any_folder(monkeypatch, tmp_path, capsys):
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(_readme_snippet("env.unwrapped.driving"), "README.md", "exec"), namespace)
    frame = namespace["frame"]
    assert frame.dtype == np.uint8 and frame.shape[2] == 3
    assert "10 frames/s" in capsys.readouterr().out


def test_readme_vector_snippet_runs_as_printed(monkeypatch, tmp_path, capsys):
    monkeypatch.chdir(tmp_path)
    exec(compile(_readme_snippet("gymnasium.make_vec"), "README.md", "exec"), {})
    assert capsys.readouterr().out.split("\n")[:2] == ["(4, 3)", "(4,)"]
