"""A learner built for a training config (`make_learner`) and opened from a run folder
(`load_learner`): the one place that wires the environment's inputs and controllers to the vector
Q-net. Evaluation, policies, Pareto fronts and animations open runs through here, not through the
training loop."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from pmrobot.env.controller import steered_field
from pmrobot.env.rewards import OBJECTIVES
from pmrobot.env.sensors import input_scale
from pmrobot.env.settings import FIELD_BEARINGS
from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import TrainConfig, load_config
from pmrobot.learn.learner import Learner
from pmrobot.learn.runfolder import RunFileError, TrainingRefused, load_checkpoint, load_model
from pmrobot.world.worldfile import load_world


def make_learner(cfg: TrainConfig, env: WorldEnv, seeds: tuple[int, ...] | None = None) -> Learner:
    """The learner of `cfg` (its seed, or each of `seeds` side by side)."""
    offset, scale = input_scale(env.world, danger=cfg.env.danger_inputs)
    if cfg.env.time_input:
        offset, scale = np.append(offset, 0.5), np.append(scale, 0.5)  # the fraction of time left, to [-1, 1]
    if cfg.env.field_inputs:
        offset, scale = np.append(offset, [0.0] * len(FIELD_BEARINGS)), np.append(scale, [math.pi] * len(FIELD_BEARINGS))
    controllers = tuple(steered_field(cfg.env.controller, name) for name in OBJECTIVES)
    return Learner(cfg.learner, cfg.env.qnet_torque_bound, offset, scale, len(OBJECTIVES), seeds or (cfg.seed,), controllers)


def load_learner(run_dir: Path) -> tuple[TrainConfig, WorldEnv, Learner]:
    """The config, environment and trained learner of a run folder (final model, else last checkpoint);
    RunFileError if a file is unusable."""
    run_dir = Path(run_dir)
    cfg = load_config(run_dir / "config.yaml")
    env = WorldEnv(load_world(run_dir / "world.yaml"), cfg.env)
    learner = make_learner(cfg, env)
    model, checkpoint = run_dir / "model.pt", run_dir / "checkpoint.pt"
    try:
        if model.exists():
            learner.net.load_parameters(load_model(model))
        elif checkpoint.exists():
            learner.load_state_dict(load_checkpoint(checkpoint)["learner"])
        else:
            raise TrainingRefused(f"{run_dir} holds no model.pt or checkpoint.pt: not a training run folder")
    except (RuntimeError, KeyError, TypeError, ValueError) as exc:  # tensors of other shapes than config.yaml's
        raise RunFileError(f"{model if model.exists() else checkpoint}: does not fit {run_dir / 'config.yaml'} ({exc})") from None
    return cfg, env, learner
