"""The best policy that needs no learning, per behaviour: on the controller that behaviour drives,
each constant Q-net torque pair of the learner's grid held from start to target, scored on that
behaviour's own objective. A learned behaviour's result counts against this, not against the
controller alone: a constant offset needs no Q-net.

Own objectives (among the rollouts that arrive, those without a collision first): energy, the least
energy; hasty, the least time; safe, the least time in danger, then the largest minimum distance from it.
"""

from __future__ import annotations

from pmrobot.env.controller import steered_field
from pmrobot.env.rewards import OBJECTIVES
from pmrobot.env.world_env import WorldEnv
from pmrobot.experiments.evaluation.claims import PREFIX, own_score
from pmrobot.learn.rollouts import run_actions
from pmrobot.physics.torques import torque_grid


def best_constants(env: WorldEnv, bound: float, grid_size: int, metrics, options: dict | None = None) -> dict[str, dict]:
    """{behaviour: the metrics of its best constant pair, with "u_q": [u_qr, u_ql]}, from one rollout
    per pair and controller (behaviours that steer down the same field share the rollouts).
    `metrics(episode) -> dict` is the evaluation's own read-out; `options`: the task (reset's options)."""
    grid = torque_grid(bound, grid_size)
    controller = env.config.controller
    rollouts: dict[tuple, dict] = {}
    out = {}
    for name in OBJECTIVES:
        field = steered_field(controller, name)
        best = None
        for pair in grid:
            key = (field, float(pair[0]), float(pair[1]))
            if key not in rollouts:
                u_q = pair.astype(float)
                episode = run_actions(env, lambda obs, info, u=u_q: u, PREFIX + name, driver=lambda n=name: n, options=options)
                m = {k: v for k, v in metrics(episode).items() if k not in ("in_charge_s", "switches")}
                rollouts[key] = {**m, "u_q": [round(float(pair[0]), 9), round(float(pair[1]), 9)]}
            candidate = rollouts[key]
            if best is None or own_score(name, candidate) < own_score(name, best):
                best = candidate
        out[name] = dict(best)
    return out


