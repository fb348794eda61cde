"""`pmrobot pareto`: what the learned behaviours, and selectors mixing them, achieve on the objectives'
own metrics, as points in (time, energy, danger exposure), all to be minimised.

Per run (a trained seed), each point is one greedy rollout (the environment is deterministic, so
one is all there is): the three pure behaviours, the controller alone, every weight vector of a
simplex grid (`weights_grid` divisions per axis, the vertices being the pure behaviours) and every
rules file given. Points from other methods (`--peer`, e.g. MORL-Baselines' Envelope) come as JSON.

Only rollouts that reach the target count. The non-dominated set is taken per run and method, and
its hypervolume against one reference point for the whole call: per axis, 1.1 x the largest value
of any counted point of any run or method, and every axis divided by it, so a hypervolume is the
fraction of the box [0, ref] that the front dominates (1 would be a point at the origin). The
hypervolume is computed exactly by moocore (`moocore.hypervolume`); the tests check it against
pymoo's `HV` where pymoo is installed.

Beside the fronts, not counted in any hypervolume (`references`): the best constant torque pair of
each behaviour (the best policy that needs no learning, from the first run's evaluation.json) and
the reference optimum of each objective (`pmrobot optimum`, where one ships for the world and torque
box).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.evaluation.claims import PREFIX
from pmrobot.experiments.fronts.front import EXTRA_METRICS, METRICS, REFERENCE_FACTOR, hypervolume, non_dominated, simplex_weights
from pmrobot.experiments.fronts.peers import load_peer
from pmrobot.experiments.optimum.gaps import optimum_of_run


class ParetoError(Exception):
    """A peer file cannot be used (its message says why)."""


def run_points(run_dir: str | Path, divisions: int, rules: list[str | Path]) -> dict:
    """The points of one trained run: {"seed", "world", "points": [{"method", "label", "kind", ...metrics}]}."""
    from pmrobot.experiments.evaluation.run import episode_metrics
    from pmrobot.learn.build import load_learner, require_values
    from pmrobot.learn.policy import Policy
    from pmrobot.learn.rollouts import evaluate_greedy, run_policy
    from pmrobot.learn.selection import Weights, load_rules

    cfg, env, learner = load_learner(Path(run_dir))
    require_values(cfg, f"{run_dir}: a Pareto front")
    points = []
    gammas = np.asarray(cfg.learner.gammas()[: len(OBJECTIVES)], dtype=float)
    obs0, _ = env.reset()
    q0 = learner.q_grid(learner.state_inputs(obs0[None]))[0].astype(float)  # (objectives, candidates) at the start

    def add(kind: str, label: str, ep) -> None:
        m = episode_metrics(ep)
        method = "controller alone" if kind == "controller" else "vector Q-net"
        point = {"method": method, "kind": kind, "label": label, "reached": m["reached"]}
        point.update({k: m[k] for k in METRICS + EXTRA_METRICS})
        if ep.in_charge_s is not None:
            point["in_charge_s"], point["switches"] = ep.in_charge_s, ep.switches
        if kind != "controller":  # what each Q_k predicted at the start, and what the rollout returned
            tr = ep.trajectory
            u_q = np.array([tr["u_r"][0] - tr["u_cr"][0], tr["u_l"][0] - tr["u_cl"][0]])
            first = int(np.argmin(np.abs(learner.grid - u_q).sum(axis=1)))
            rewards = np.asarray(tr["rewards"], dtype=float)
            discounts = gammas[None, :] ** np.arange(len(rewards))[:, None]
            point["q_start"] = dict(zip(OBJECTIVES, map(float, q0[:, first])))
            point["discounted_return"] = dict(zip(OBJECTIVES, map(float, (discounts * rewards).sum(axis=0))))
        points.append(point)

    for ep in evaluate_greedy(env, learner, record=True):
        add("controller" if ep.behaviour.startswith("potential_field") else "behaviour", ep.behaviour, ep)
    for w in simplex_weights(divisions):
        if max(w) < 1.0:  # the vertices are the pure behaviours
            selector = Weights(w)
            add("weights", selector.name, run_policy(env, Policy(learner, selector, cfg, env.world), record=True))
    for path in rules:
        selector = load_rules(path)
        add("rules", selector.name, run_policy(env, Policy(learner, selector, cfg, env.world), record=True))
    return {"run": str(run_dir), "seed": cfg.seed, "world": env.world.name, "recipe": cfg.recipe, "points": points}


def pareto(run_dirs: list[str | Path], divisions: int = 4, rules: list[str | Path] = (), peers: list[str | Path] = ()) -> dict:
    """Every run's points, each method's front and hypervolume per seed, and the summary."""
    from pmrobot.experiments.evaluation.stats import ci95

    peer_data = [load_peer(p) for p in peers]  # a bad peer file is said before any rollout
    runs = [run_points(d, divisions, list(rules)) for d in run_dirs]
    all_runs = runs + [r for peer in peer_data for r in peer["runs"]]
    counted = [[p[k] for k in METRICS] for r in all_runs for p in r["points"] if p["reached"]]
    if not counted:
        reference = np.ones(len(METRICS))
    else:
        reference = REFERENCE_FACTOR * np.max(np.asarray(counted), axis=0)
    methods: dict[str, list[dict]] = {}
    for r in all_runs:
        by_method: dict[str, list[dict]] = {}
        for p in r["points"]:
            by_method.setdefault(p["method"], []).append(p)
        for method, points in by_method.items():
            reached = [p for p in points if p["reached"]]
            values = np.asarray([[p[k] for k in METRICS] for p in reached]).reshape(-1, len(METRICS))
            mask = non_dominated(values) if len(values) else np.zeros(0, dtype=bool)
            for p, on_front in zip(reached, mask):
                p["front"] = bool(on_front)
            for p in points:
                p.setdefault("front", False)
            methods.setdefault(method, []).append(
                {"seed": r["seed"], "points": len(points), "reached": len(reached), "front": int(mask.sum()),
                 "hypervolume": hypervolume(values[mask], reference) if len(values) else 0.0}
            )
    summary = {}
    for method, rows in methods.items():
        hv = np.asarray([row["hypervolume"] for row in rows])
        summary[method] = {
            "seeds": [row["seed"] for row in rows], "hypervolume_mean": float(hv.mean()), "hypervolume_ci95": float(ci95(hv)),
            "per_seed": rows,
        }
    by_label: dict[tuple[str, str], list[dict]] = {}
    for r in all_runs:
        for p in r["points"]:
            by_label.setdefault((p["method"], p["label"]), []).append(p)
    labels = []
    for (method, label), points in by_label.items():
        row = {"method": method, "label": label, "kind": points[0]["kind"], "seeds": len(points), "reached": sum(p["reached"] for p in points)}
        for key in METRICS + EXTRA_METRICS:
            values = np.asarray([p[key] for p in points if key in p], dtype=float)
            if len(values):
                row[key] = {"mean": float(values.mean()), "ci95": float(ci95(values))}
        switches = [p["switches"] for p in points if "switches" in p]
        if switches:
            row["switches_mean"] = float(np.mean(switches))
        labels.append(row)
    gap = q_prediction_gap([p for r in runs for p in r["points"]])
    return {
        "references": references(run_dirs[0]) if run_dirs else [],
        "metrics": list(METRICS),
        "q_prediction_gap": gap,
        "by_label": labels,
        "reference_point": dict(zip(METRICS, map(float, reference))),
        "reference_rule": f"{REFERENCE_FACTOR} x the largest value of any point that reached the target, per metric; axes divided by it",
        "weights_grid": divisions,
        "rules": [str(r) for r in rules],
        "runs": all_runs,
        "methods": summary,
        "peers": [peer["meta"] for peer in peer_data],
    }


def references(run_dir: str | Path) -> list[dict]:
    """The best constants of a run's evaluation and its world's optimum, as points (not in any front)."""
    run_dir, out = Path(run_dir), []
    keys = ("reached", *METRICS, *EXTRA_METRICS)
    evaluation = run_dir / "evaluation.json"
    if evaluation.exists():
        behaviours = json.loads(evaluation.read_text())["behaviours"]
        out += [{"kind": "constant", "label": PREFIX + b, **{k: behaviours[PREFIX + b].get(k) for k in keys}} for b in OBJECTIVES if PREFIX + b in behaviours]
    optimum = optimum_of_run(run_dir)
    if optimum is not None:
        out += [{"kind": "optimum", "label": f"optimum_{o}", **{k: optimum[o].get(k) for k in keys}} for o in OBJECTIVES if o in optimum]
    return out


def q_prediction_gap(points: list[dict]) -> dict:
    """How far each Q_k's value at the start is from the discounted return of objective k that the
    rollout actually collected: for behaviour k driving alone (the policy Q_k values), and for the
    weighted mixtures (which it does not). Mean absolute error over points, and relative to the mean
    absolute return."""
    out = {}
    for k in OBJECTIVES:
        for group, select in (("own behaviour", lambda p, k=k: p["kind"] == "behaviour" and p["label"] == k),
                              ("mixtures", lambda p: p["kind"] == "weights")):
            chosen = [p for p in points if select(p) and "q_start" in p]
            if not chosen:
                continue
            errors = np.array([p["q_start"][k] - p["discounted_return"][k] for p in chosen])
            scale = np.mean([abs(p["discounted_return"][k]) for p in chosen])
            out.setdefault(k, {})[group] = {
                "points": len(chosen), "mean_abs_error": float(np.abs(errors).mean()),
                "relative": float(np.abs(errors).mean() / scale) if scale > 0 else float("nan"),
            }
    return out


