"""A modern MORL peer on the same environment: MORL-Baselines' Envelope Q-learning (Yang et al. 2019)
on `WorldEnv`, for `pmrobot pareto --peer` (the `morl` extra: pip install -e ".[morl]").

The agent sees what the vector Q-net sees: the same observations, normalised the same way (the
learner's offsets and scales), the same 5 x 5 torque grid as discrete actions (`DiscreteTorques`),
added to the same controller, and the same reward vector of the run's recipe. It trains for a given
number of environment steps (`pmrobot envelope --steps-of RUN_DIR...`: as many as those runs' 1000
trials took), then one greedy rollout per weight vector of the simplex grid gives its points on the
objectives' own metrics (time, energy, danger exposure), as `pmrobot pareto` measures ours.

Settings (library defaults unless said): Adam 3e-4, two hidden layers of 128 (the default four of 256 cost
much longer on a CPU core: 57 steps/s with two layers of 256, 98 with two of 128), batch 64, replay of all steps, prioritised replay,
epsilon 1 -> 0.05 and the homotopy lambda 0 -> 1 over the first half of the steps, 1000 random steps
first, target network every 1000 steps, gamma 0.98 (about a 5 s horizon at dt 0.1; ours 0.9 / 0.8
per step), weights sampled per episode as the paper does. No wandb (`log=False`).

Known trap, and how it is avoided: morl-baselines 1.3.0's `train` computes evaluation weights with
`equally_spaced_weights`, which passes `seed=` to pymoo's Riesz-energy reference directions; pymoo
then runs with `random_state=None` (with pymoo 0.6.2 here it does not raise, but the seed has no
effect: seeds 1 and 42 give the same weights; other pymoo releases fail there). `train` never uses
them without wandb, so during training this module replaces the name `equally_spaced_weights` in
the Envelope module's namespace with the simplex grid of `pmrobot.experiments.fronts.pareto` (`_no_energy_weights`),
restoring it afterwards; the installed package is not edited.
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

from pmrobot.env.world_env import WorldEnv
from pmrobot.env.wrappers import DiscreteTorques
from pmrobot.experiments.fronts.pareto import METRICS, simplex_weights
from pmrobot.learn.config import TrainConfig

EXTRA = "pip install -e '.[morl]'"
METHOD = "Envelope (MORL-Baselines)"


class PeerError(Exception):
    """The peer cannot run as asked (its message says why)."""


def require_morl():
    try:
        from morl_baselines.multi_policy.envelope import envelope
    except ImportError as exc:
        raise PeerError(f"the Envelope peer needs morl-baselines ({exc}); install it with {EXTRA}") from None
    return envelope


def make_env(world, cfg: TrainConfig) -> gym.Env:
    """WorldEnv with the torque grid as discrete actions and the learner's observation scaling."""
    base = WorldEnv(world, cfg.env)
    offset, scale = base.input_offset, base.input_scale
    env = DiscreteTorques(base, size=cfg.learner.grid_size)
    low = (base.observation_space.low - offset) / scale
    high = (base.observation_space.high - offset) / scale
    space = gym.spaces.Box(np.minimum(low, high), np.maximum(low, high), dtype=np.float32)
    env = gym.wrappers.TransformObservation(env, lambda o: ((o - offset) / scale).astype(np.float32), space)
    env.reward_space = base.reward_space  # what MO agents read
    env.reward_dim = base.reward_dim
    return env


@contextlib.contextmanager
def _no_energy_weights(envelope_module):
    original = envelope_module.equally_spaced_weights

    def grid(dim: int, n: int, seed: int = 42):
        divisions = 1
        while len(simplex_weights(divisions)) < n:
            divisions += 1
        return [np.asarray(w, dtype=np.float32) for w in simplex_weights(divisions)][:n] if dim == 3 else original(dim, n, seed)

    envelope_module.equally_spaced_weights = grid
    try:
        yield
    finally:
        envelope_module.equally_spaced_weights = original


def train_envelope(world, cfg: TrainConfig, seed: int, steps: int):
    """A trained Envelope agent and its environment, and the wall time of training [s]."""
    import torch

    envelope = require_morl()
    torch.manual_seed(seed)
    torch.set_num_threads(1)
    env = make_env(world, cfg)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    half = max(1, steps // 2)
    agent = envelope.Envelope(
        env, learning_rate=3e-4, initial_epsilon=1.0, final_epsilon=0.05, epsilon_decay_steps=half,
        target_net_update_freq=1000, buffer_size=max(steps, 1000), net_arch=[128, 128], batch_size=64,
        learning_starts=min(1000, max(steps // 10, 1)), gamma=0.98, initial_homotopy_lambda=0.0,
        final_homotopy_lambda=1.0, homotopy_decay_steps=half, log=False, seed=seed, device="cpu",
    )
    began = time.perf_counter()
    with _no_energy_weights(envelope):
        agent.train(total_timesteps=steps, eval_env=None, ref_point=None)
    return agent, env, time.perf_counter() - began


def greedy_points(agent, env, divisions: int) -> list[dict]:
    """One greedy rollout per weight vector of the simplex grid, on pareto's metrics."""
    from pmrobot.experiments.evaluation.run import episode_metrics
    from pmrobot.learn.rollouts import run_actions

    base = env.unwrapped
    grid = env.env.grid  # make_env: TransformObservation over DiscreteTorques
    points = []
    for w in simplex_weights(divisions):
        weights = np.asarray(w, dtype=np.float32)

        def act(obs, info, weights=weights):
            scaled = env.observation(obs)
            return grid[int(agent.eval(scaled, weights))]

        ep = run_actions(base, act, label=",".join(f"{x:g}" for x in w))
        m = episode_metrics(ep)
        point = {"label": ep.behaviour, "reached": m["reached"]}
        point.update({k: m[k] for k in METRICS})
        points.append(point)
    return points


def envelope_peer(world, cfg: TrainConfig, seeds: list[int], steps: list[int], divisions: int = 4, progress=None) -> dict:
    """Train one Envelope agent per seed (`steps[i]` environment steps for seeds[i]) and collect its
    points: the JSON that `pmrobot pareto --peer` reads. `progress(result)` is called after each
    seed with the result so far (the CLI writes it, so that a stopped run keeps its finished seeds)."""
    result = {
        "method": METHOD,
        "world": world.name,
        "recipe": cfg.recipe,
        "weights_grid": divisions,
        "settings": "see pmrobot/experiments/fronts/envelope.py: Adam 3e-4, layers [128, 128], batch 64, PER, epsilon 1->0.05 and homotopy 0->1 over half the steps, gamma 0.98",
        "runs": [],
    }
    for seed, n in zip(seeds, steps):
        agent, env, seconds = train_envelope(world, cfg, seed, n)
        result["runs"].append({"seed": seed, "steps": n, "wall_time_s": round(seconds, 1), "points": greedy_points(agent, env, divisions)})
        if progress is not None:
            progress(result)
    return result


def steps_of(run_dirs: list[str | Path]) -> list[tuple[int, int]]:
    """(seed, environment steps of its trials) of each run folder."""
    from pmrobot.learn.config import load_config
    from pmrobot.learn.runfolder import read_csv

    out = []
    for d in run_dirs:
        d = Path(d)
        cfg = load_config(d / "config.yaml")
        out.append((cfg.seed, sum(int(row["steps"]) for row in read_csv(d / "metrics.csv"))))
    return out
