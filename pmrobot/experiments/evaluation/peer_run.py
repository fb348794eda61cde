"""`pmrobot evaluate` of a stock learner's run folder (`pmrobot peer`): its greedy route beside the
same baselines our behaviours stand beside — the controller alone, the best constant Q-net torque
pair on the same controller for its objective, the reference optimum — with the same claims, margins
and share of the room closed, in an evaluation.json that `compare`, `report` and `sweep` read as
they read ours. A peer learns one objective, so its read-out has that behaviour's row only."""

from __future__ import annotations

import json
from pathlib import Path

from pmrobot.experiments.evaluation.baselines import best_constants
from pmrobot.experiments.evaluation.claims import PREFIX, bar_halves, learning_claims, learning_margins, room_closed
from pmrobot.experiments.optimum.gaps import beaten, gaps, optimum_for, summary
from pmrobot.files.atomic import atomic_write_text
from pmrobot.learn.peer import load_peer, peer_name
from pmrobot.learn.rollouts import run_episode
from pmrobot.learn.runfolder import read_csv


def beats_controller(objective: str, m: dict, controller: dict) -> bool:
    """The paper's '<b> beats the controller' claim for one behaviour (as `run.orderings` has it)."""
    if not m["reached"]:
        return False
    if objective == "energy":
        return m["energy"] < controller["energy"]
    if objective == "hasty":
        return m["time_s"] < controller["time_s"]
    return m["danger_time_s"] <= controller["danger_time_s"] and m["min_danger_distance_m"] > controller["min_danger_distance_m"]


def evaluate_peer(run_dir: str | Path, figures: bool = True, optimum: str | Path | None = None, world: str | Path | None = None) -> dict:
    """Greedy rollout of a peer's run; writes evaluation.json (evaluation-<world>.json on another
    `world`) and, with `figures`, its route and learning curve into the run folder."""
    from pmrobot.experiments.evaluation.readout import certificate_of, episode_metrics, transfer_env
    from pmrobot.world.worldfile import load_world

    run_dir = Path(run_dir)
    cfg, env, policy = load_peer(run_dir)
    trained_on, suffix = env.world.name, ""
    if world is not None:
        env, suffix = transfer_env(run_dir, cfg, env, world), f"-{load_world(world).name}"
    objective = cfg.peer.objective
    reference = optimum_for(env.world, cfg.env, optimum)
    episode = policy(env, record=figures)
    controller = run_episode(env, None, None, "controller", record=figures)
    behaviours = {objective: episode_metrics(episode), "potential_field": episode_metrics(controller)}
    constants = best_constants(env, cfg.env.qnet_torque_bound, cfg.learner.grid_size, episode_metrics)
    behaviours[PREFIX + objective] = constants[objective]
    trials = read_csv(run_dir / "metrics.csv") if (run_dir / "metrics.csv").exists() else []
    curve = read_csv(run_dir / "evals.csv") if (run_dir / "evals.csv").exists() else []
    steps_done = int(curve[-1]["env_steps"]) if curve else cfg.peer.steps  # PPO trains in whole rollouts: a little past peer.steps
    best = summary(reference) if reference is not None else None
    claims = {f"{objective}_beats_controller": beats_controller(objective, behaviours[objective], behaviours["potential_field"]),
              **learning_claims(behaviours, best)}
    result = {
        "physics": certificate_of(run_dir),
        "world": env.world.name,
        "trained_on": trained_on,
        "run": str(run_dir),
        "recipe": cfg.recipe,
        "seed": cfg.seed,
        "cross_criticism": False,
        "peer": {"algo": cfg.peer.algo, "objective": objective, "name": peer_name(cfg), "env_steps": steps_done},
        "trials": len(trials),
        "behaviours": behaviours,
        "orderings": claims,
        "learning_margins": {k: round(v, 6) for k, v in learning_margins(behaviours).items()},
        "bar_halves": bar_halves(claims),
        "room_closed": room_closed(behaviours, best),
        "optimum": None,
    }
    if reference is not None:
        result["optimum"] = {"source": reference["source"], **best}
        result["optimum_gaps"] = gaps(behaviours, best)
        result["beats_optimum"] = beaten(result["optimum_gaps"])
    atomic_write_text(run_dir / f"evaluation{suffix}.json", json.dumps(result, indent=2) + "\n")
    if figures:
        from pmrobot.experiments.media.plots import plot_peer_curve, plot_trajectories

        episode.behaviour = peer_name(cfg)
        plot_trajectories(env.base_world, [episode, controller], run_dir / f"trajectories{suffix}.png")
        if (run_dir / "evals.csv").exists() and not suffix:
            plot_peer_curve(read_csv(run_dir / "evals.csv"), objective, behaviours[PREFIX + objective], (best or {}).get(objective),
                            peer_name(cfg), run_dir / "learning_curves.png")
    return result
