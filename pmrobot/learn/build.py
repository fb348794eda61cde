"""A learner built for a training config (`make_learner`) and opened from a run folder
(`load_learner`): the one place that wires the environment's inputs and controllers to the vector
Q-net. Evaluation, policies, Pareto fronts and animations open runs through here, not through the
training loop."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from pmrobot.env.controller import steered_field
from pmrobot.env.rewards import OBJECTIVES
from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import TrainConfig, load_config
from pmrobot.learn.learner import GridActing, Learner
from pmrobot.learn.runfolder import RunFileError, TrainingRefused, load_checkpoint, load_model
from pmrobot.world.worldfile import load_world

STORE_BYTES_LIMIT = 8 * 2**30
"""the most memory the fitted learner's stores may take, all seeds together: a third of this machine's"""


def make_learner(cfg: TrainConfig, env: WorldEnv, seeds: tuple[int, ...] | None = None) -> GridActing:
    """The learner of `cfg` (its seed, or each of `seeds` side by side): the paper's online `Learner`,
    the `FittedLearner` or the `VectorActorCritic` (`learner.kind`). TrainingRefused if the fitted stores could outgrow memory."""
    offset, scale = env.input_offset, env.input_scale
    controllers = tuple(steered_field(cfg.env.controller, name) for name in OBJECTIVES)
    seeds = seeds or (cfg.seed,)
    if cfg.learner.kind == "fitted":
        from pmrobot.learn.fitted import FittedLearner, store_bytes

        need = len(seeds) * store_bytes(cfg.learner, len(offset), len(OBJECTIVES))
        if need > STORE_BYTES_LIMIT:
            raise TrainingRefused(
                f"learner.store_capacity {cfg.learner.store_capacity:,} x {len(seeds)} seed(s) could take {need / 2**30:.1f} GiB, "
                f"past the limit of {STORE_BYTES_LIMIT / 2**30:.0f} GiB; lower store_capacity or train fewer seeds at once"
            )
        return FittedLearner(cfg.learner, cfg.env.qnet_torque_bound, offset, scale, len(OBJECTIVES), seeds, controllers)
    if cfg.learner.kind == "actor_critic":
        from pmrobot.learn.actor_critic import VectorActorCritic

        return VectorActorCritic(cfg.learner, cfg.env.qnet_torque_bound, offset, scale, len(OBJECTIVES), seeds, controllers)
    return Learner(cfg.learner, cfg.env.qnet_torque_bound, offset, scale, len(OBJECTIVES), seeds, controllers)


def load_learner(run_dir: Path) -> tuple[TrainConfig, WorldEnv, GridActing]:
    """The config, environment and trained learner of a run folder (final model, else last checkpoint);
    RunFileError if a file is unusable."""
    run_dir = Path(run_dir)
    cfg = load_config(run_dir / "config.yaml")
    env = WorldEnv(load_world(run_dir / "world.yaml"), dataclasses.replace(cfg.env, tasks=False))  # evaluations name their tasks
    learner = make_learner(cfg, env)
    model, checkpoint = run_dir / "model.pt", run_dir / "checkpoint.pt"
    try:
        if model.exists():
            learner.load_net(load_model(model))
        elif checkpoint.exists():
            learner.load_state_dict(load_checkpoint(checkpoint)["learner"])
        else:
            raise TrainingRefused(f"{run_dir} holds no model.pt or checkpoint.pt: not a training run folder")
    except (RuntimeError, KeyError, TypeError, ValueError) as exc:  # tensors of other shapes than config.yaml's
        raise RunFileError(f"{model if model.exists() else checkpoint}: does not fit {run_dir / 'config.yaml'} ({exc})") from None
    return cfg, env, learner


def require_values(cfg: TrainConfig, what: str) -> None:
    """RunFileError if the run's learner has no values to weigh one behaviour against another (an
    actor-critic's `q_grid` holds log-probabilities): `what` says what needed them."""
    if cfg.learner.kind == "actor_critic":
        raise RunFileError(f"{what} weighs one behaviour's values against another's, and an actor-critic run "
                           "(learner.kind actor_critic) has policies, not values; name one behaviour (energy, hasty, safe), or use a Q-net run")
