"""A stock learner beside the vector Q-net: Stable-Baselines3's PPO or DQN on one objective, on the
recipe's own environment, into a run folder that `evaluate`, `compare`, `report` and `sweep` read
as they read ours (the `ecosystem` extra: pip install -e '.[ecosystem]').

What the peer sees is what the vector Q-net sees: `WorldEnv` with the run's `env`, `controller` and
`rewards` settings, the Q-net's torque grid as `Discrete(grid_size**2)` (`DiscreteTorques`: each
action adds that pair to the controller's torques), and one objective's reward alone
(`ScalarReward` with a one-hot weight: the very reward our learner's component learns from). PPO
collects whole rollouts of 2048 steps, so it trains a little past `peer.steps` (200,000 asked are
200,704 done); the files give the steps done. The
observations go in raw, as a user of SB3 would pass them. The agent is SB3's, at its defaults
(MlpPolicy: two layers of 64; gamma 0.99; PPO n_steps 2048, 10 epochs; DQN learning_starts 100,
train_freq 4, target update every 10,000 steps), except for the keys of the config's `peer` section
(`PeerConfig`: PPO's minibatch 256, DQN's buffer 200,000 and exploration over 30 % of the steps).

Every `peer.eval_every` environment steps, and at the end, the policy drives one greedy
(deterministic) episode from the world's start on a separate environment: a row of `evals.csv` with
`env_steps`, the learning curve. Every training episode is a row of `metrics.csv`, as a trial of
ours is. The run folder holds config.yaml (with the `peer` section), world.yaml, physics.json (the
dynamics cross-check, which refuses to train when it fails, as training does), metrics.csv,
evals.csv and model.pt: the policy's weights as tensors (`runfolder.save_peer`), read back
weights-only and loaded into a policy rebuilt from config.yaml (`load_peer`). SB3's own zip is
never written: it pickles, and opening it could run code.

The same seed and config give the same run on one machine (torch on one thread, SB3 seeded).
"""

from __future__ import annotations

import collections
import dataclasses
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.env.world_env import WorldEnv
from pmrobot.env.wrappers import DiscreteTorques, ScalarReward
from pmrobot.files.atomic import atomic_write_text
from pmrobot.learn.config import TrainConfig, config_to_yaml, load_config
from pmrobot.learn.rollouts import Episode, EpisodeSpec, Rollout, run_actions
from pmrobot.learn.runfolder import (
    LOCK_NAME,
    PHYSICS_NAME,
    RunFileError,
    RunLock,
    TrainingRefused,
    csv_text,
    load_peer_policy,
    save_peer,
    untaken,
)
from pmrobot.world.worldfile import World, load_world

EXTRA = "pip install -e '.[ecosystem]'"
ALGOS = {"ppo": "PPO", "dqn": "DQN"}
EVAL_FIELDS = ("env_steps", "trial", "behaviour", "steps", *(f"return_{o}" for o in OBJECTIVES), "reached", "time_s", "energy",
               "danger_time_s", "min_danger_distance_m", "collisions", "path_length_m", "top_action_share")
"""evals.csv of a peer: our evals.csv's columns (trial: training episodes finished) with the environment
steps of training so far first, and the share of steps at the most common torque pair"""


class PeerError(Exception):
    """The peer cannot run as asked (its message says why)."""


def is_peer(cfg: TrainConfig) -> bool:
    return cfg.peer.algo != "none"


def peer_name(cfg: TrainConfig) -> str:
    """'PPO safe', 'DQN energy': what tables call the peer."""
    return f"{ALGOS[cfg.peer.algo]} {cfg.peer.objective}"


def require_sb3():
    try:
        import stable_baselines3
    except ImportError as exc:
        raise PeerError(f"a stock learner needs Stable-Baselines3 ({exc}); install it with {EXTRA}") from None
    return stable_baselines3


def check_peer(cfg: TrainConfig, world: World) -> None:
    """PeerError where the config cannot be a peer's run."""
    if not is_peer(cfg):
        raise PeerError("the config has no peer (peer.algo: none): set peer.algo to ppo or dqn")
    if cfg.env.tasks:
        raise PeerError("a peer trains on the world's own start and target: set env.tasks: false")


def peer_env(world: World, cfg: TrainConfig) -> tuple[WorldEnv, ScalarReward]:
    """The recipe's environment (tasks off) and the peer's view of it: the torque grid as discrete
    actions, the objective's reward alone. The controller steers as it does for that behaviour."""
    base = WorldEnv(world, dataclasses.replace(cfg.env, tasks=False))
    base.driving = cfg.peer.objective
    weights = [1.0 if o == cfg.peer.objective else 0.0 for o in OBJECTIVES]
    return base, ScalarReward(DiscreteTorques(base, size=cfg.learner.grid_size), weights=weights)


def make_agent(cfg: TrainConfig, env, seed: int, for_loading: bool = False):
    """SB3's agent for `cfg.peer` on `env` (`for_loading`: with the smallest buffers, to take weights)."""
    import torch

    sb3 = require_sb3()
    torch.set_num_threads(1)
    p = cfg.peer
    common = {"gamma": p.gamma, "seed": seed, "device": "cpu", "verbose": 0}
    if p.algo == "ppo":
        return sb3.PPO("MlpPolicy", env, batch_size=p.ppo_batch_size, **common)
    return sb3.DQN("MlpPolicy", env, buffer_size=1 if for_loading else p.dqn_buffer_size, exploration_fraction=p.dqn_exploration_fraction, **common)


def greedy_episode(agent, base: WorldEnv, grid: np.ndarray, objective: str, record: bool = False) -> Episode:
    """One deterministic episode of the agent from the world's start, on `base` (WorldEnv)."""
    counts: collections.Counter = collections.Counter()

    def act(obs, info):
        action, _ = agent.predict(obs, deterministic=True)
        counts[int(action)] += 1
        return grid[int(action)]

    ep = run_actions(base, act, objective, record=record, driver=lambda: objective)
    ep.top_action_share = max(counts.values()) / max(ep.steps, 1)
    return ep


def _tallied(env, base: WorldEnv, objective: str, trials: list[dict]):
    """`env` (the peer's view) wrapped so that every training episode becomes a metrics row in
    `trials`, tallied as our trials are (before SB3's vector env resets it)."""
    import gymnasium as gym

    grid = env.env.grid
    spec = EpisodeSpec(OBJECTIVES.index(objective), "learn")

    class Tally(gym.Wrapper):
        rollout: Rollout | None = None

        def reset(self, **kwargs):
            obs, info = self.env.reset(**kwargs)
            self.rollout = Rollout(base, spec, first=(obs, info))
            return obs, info

        def step(self, action):
            obs, reward, terminated, truncated, info = self.env.step(action)
            self.rollout.add(obs, info["vector_reward"], info, grid[int(action)])
            if terminated or truncated:
                trials.append(self.rollout.finish(terminated, info).row(len(trials) + 1))
            return obs, reward, terminated, truncated, info

    return Tally(env)


class _Curve:
    """SB3's callback: every `eval_every` steps a greedy rollout (a row of evals.csv), and the progress bar."""

    def __init__(self, cfg: TrainConfig, eval_base: WorldEnv, grid: np.ndarray, run_dir: Path, trials: list[dict], progress):
        from stable_baselines3.common.callbacks import BaseCallback

        outer = self

        class Callback(BaseCallback):
            def _on_step(self) -> bool:
                outer.step(self.num_timesteps)
                return True

        self.callback = Callback()
        self.cfg, self.eval_base, self.grid, self.run_dir, self.trials, self.progress = cfg, eval_base, grid, run_dir, trials, progress
        self.evals: list[dict] = []
        self.began = time.perf_counter()
        self.agent = None

    def step(self, steps: int) -> None:
        every = self.cfg.peer.eval_every
        if every and steps % every == 0:
            self.evaluate(steps)
        if self.progress is not None:
            self.progress(steps, self.cfg.peer.steps, self.evals[-1] if self.evals else None, steps / max(time.perf_counter() - self.began, 1e-9))

    def evaluate(self, steps: int) -> None:
        ep = greedy_episode(self.agent, self.eval_base, self.grid, self.cfg.peer.objective)
        self.evals.append({"env_steps": steps, **ep.row(len(self.trials), with_random=False), "top_action_share": round(ep.top_action_share, 6)})
        self.save_rows()

    def save_rows(self) -> None:
        from pmrobot.learn.training import TRIAL_FIELDS

        atomic_write_text(self.run_dir / "metrics.csv", csv_text(self.trials, TRIAL_FIELDS))
        atomic_write_text(self.run_dir / "evals.csv", csv_text(self.evals, EVAL_FIELDS))


def default_peer_dir(world: World, cfg: TrainConfig, root: Path = Path("runs")) -> Path:
    """runs/<world>-<algo>-<objective>-seed<S>, with -2, -3, ... appended if taken."""
    return untaken(root / f"{world.name}-{cfg.peer.algo}-{cfg.peer.objective}-seed{cfg.seed}")


def train_peer(world_path: str | Path, cfg: TrainConfig, run_dir: str | Path, progress=None) -> Path:
    """Train the peer of `cfg` on one world into `run_dir` (new or empty); the run folder.
    `progress(steps done, steps in all, the last greedy row or None, steps per second)`.
    TrainingRefused if the folder holds a run or the dynamics cross-check fails; PeerError if the
    config is no peer's or SB3 is missing. A Ctrl-C stops it: the curve so far stays in evals.csv,
    no model.pt is written."""
    import json

    import torch

    from pmrobot.learn.training import check_dynamics
    from pmrobot.world.worldset import world_set_paths

    require_sb3()
    paths = world_set_paths([world_path])
    if len(paths) != 1:
        raise PeerError(f"a peer trains on one world; {world_path} names {len(paths)}")
    world = load_world(paths[0])
    check_peer(cfg, world)
    run_dir = Path(run_dir)
    if run_dir.exists() and any(p.name != LOCK_NAME for p in run_dir.iterdir()):
        raise TrainingRefused(f"{run_dir} already exists and is not empty; choose another --out")
    with RunLock(run_dir):
        physics = json.dumps(check_dynamics(world, cfg), indent=2) + "\n"
        atomic_write_text(run_dir / "config.yaml", config_to_yaml(cfg))
        atomic_write_text(run_dir / "world.yaml", paths[0].read_text(encoding="utf-8"))
        atomic_write_text(run_dir / PHYSICS_NAME, physics)
        torch.manual_seed(cfg.seed)
        train_base, env = peer_env(world, cfg)
        eval_base, _ = peer_env(world, cfg)
        trials: list[dict] = []
        curve = _Curve(cfg, eval_base, env.env.grid, run_dir, trials, progress)
        agent = make_agent(cfg, _tallied(env, train_base, cfg.peer.objective, trials), cfg.seed)
        curve.agent = agent
        agent.learn(total_timesteps=cfg.peer.steps, callback=curve.callback)
        if not curve.evals or int(curve.evals[-1]["env_steps"]) != agent.num_timesteps:
            curve.evaluate(agent.num_timesteps)  # the end: PPO collects whole rollouts, so 200,000 steps asked are 200,704 done
        save_peer(run_dir / "model.pt", cfg.peer.algo, {k: v.detach().clone() for k, v in agent.policy.state_dict().items()})
    return run_dir


def load_peer(run_dir: str | Path) -> tuple[TrainConfig, WorldEnv, Callable]:
    """The config, environment (WorldEnv) and greedy policy of a peer's run folder:
    `policy(env, record) -> Episode` drives one greedy episode. RunFileError where a file is unusable."""
    run_dir = Path(run_dir)
    cfg = load_config(run_dir / "config.yaml")
    if not is_peer(cfg):
        raise RunFileError(f"{run_dir / 'config.yaml'}: not a peer's run (no peer section)")
    world = load_world(run_dir / "world.yaml")
    base, env = peer_env(world, cfg)
    algo, state = load_peer_policy(run_dir / "model.pt")
    if algo != cfg.peer.algo:
        raise RunFileError(f"{run_dir / 'model.pt'}: holds a {algo} policy, but config.yaml says peer.algo {cfg.peer.algo}")
    agent = make_agent(cfg, env, cfg.seed, for_loading=True)
    try:
        agent.policy.load_state_dict(state)
    except (RuntimeError, KeyError) as exc:
        raise RunFileError(f"{run_dir / 'model.pt'}: does not fit {run_dir / 'config.yaml'} ({str(exc).splitlines()[0]})") from None
    grid = env.env.grid

    def policy(on: WorldEnv, record: bool = False) -> Episode:
        on.driving = cfg.peer.objective
        return greedy_episode(agent, on, grid, cfg.peer.objective, record=record)

    return cfg, base, policy
