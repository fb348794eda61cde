"""What every evaluation reads off a run folder and its episodes, whoever learned them (the vector
Q-net or a stock learner): an episode's metrics, the physics certificate, another world's environment."""

from __future__ import annotations

import json
from pathlib import Path

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.learn.rollouts import METRIC_FIELDS, Episode
from pmrobot.learn.runfolder import PHYSICS_NAME, RunFileError
from pmrobot.physics.crosscheck import certificate_line
from pmrobot.world.worldfile import load_world


def episode_metrics(ep: Episode) -> dict:
    out = {name: getattr(ep, name) for name in METRIC_FIELDS}
    out["reached"] = bool(ep.reached)
    out["collisions"] = int(ep.collisions)
    out["exposure_m"] = ep.exposure_m
    if ep.top_action_share is not None:
        out["top_action_share"] = ep.top_action_share
    out["returns"] = {o: float(r) for o, r in zip(OBJECTIVES, ep.returns)}
    if ep.in_charge_s is not None:
        out["in_charge_s"] = ep.in_charge_s
        out["switches"] = ep.switches
    return {k: (round(v, 6) if isinstance(v, float) else v) for k, v in out.items()}


def transfer_env(run_dir: Path, cfg, trained, world: str | Path):
    """The environment of another world for a trained run, with the run's settings (RunFileError if
    the learner's inputs would not line up)."""
    import dataclasses

    from pmrobot.env.world_env import WorldEnv

    env = WorldEnv(load_world(world), dataclasses.replace(cfg.env, tasks=False))
    if env.observation_space.shape != trained.observation_space.shape:
        raise RunFileError(f"{run_dir}: its learner takes {trained.observation_space.shape[0]} inputs on '{trained.world.name}', but "
                           f"'{env.world.name}' gives {env.observation_space.shape[0]} with its settings")
    return env


def certificate_of(run_dir: Path) -> dict | None:
    """The run folder's physics certificate, or None (a run trained before they were written)."""
    path = run_dir / PHYSICS_NAME
    if not path.exists():
        return None
    try:
        cert = json.loads(path.read_text(encoding="utf-8"))
        certificate_line(cert)  # every field it needs is there
    except (ValueError, KeyError, TypeError) as exc:
        raise RunFileError(f"{path}: not a physics certificate of pmrobot ({type(exc).__name__}: {exc})") from None
    return cert
