"""`pmrobot evaluate`: greedy rollouts of a trained run, the paper's orderings, figures (needs torch)."""

from __future__ import annotations

import json
from pathlib import Path

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.evaluation.baselines import best_constants
from pmrobot.experiments.evaluation.claims import PREFIX, bar_halves, learning_claims, learning_margins, room_closed
from pmrobot.experiments.evaluation.readout import certificate_of, episode_metrics, transfer_env
from pmrobot.experiments.evaluation.tasks import DEFAULT_TASKS, evaluate_tasks, format_tasks, plot_task_routes
from pmrobot.experiments.optimum.gaps import beaten, gaps, optimum_for, summary
from pmrobot.files.atomic import atomic_write_text
from pmrobot.learn.build import load_learner
from pmrobot.learn.rollouts import evaluate_greedy
from pmrobot.learn.runfolder import RunFileError, read_csv
from pmrobot.physics.crosscheck import certificate_line
from pmrobot.world.worldfile import load_world


def orderings(b: dict[str, dict]) -> dict[str, bool]:
    """The paper's claims (docs/results.md) on one evaluation's metrics."""
    e, h, s, pf = b["energy"], b["hasty"], b["safe"], b["potential_field"]
    own = b.get("potential_field_safe", pf)  # the controller the safe behaviour drives on
    return {
        "all_reach": e["reached"] and h["reached"] and s["reached"],
        "energy_least_energy": e["energy"] < min(h["energy"], s["energy"]),
        "hasty_fastest": h["time_s"] < min(e["time_s"], s["time_s"]),
        "safe_least_danger": s["danger_time_s"] <= min(e["danger_time_s"], h["danger_time_s"])
        and s["min_danger_distance_m"] > max(e["min_danger_distance_m"], h["min_danger_distance_m"]),
        "safe_slower_than_hasty": s["time_s"] > h["time_s"],
        "energy_beats_controller": e["reached"] and e["energy"] < pf["energy"],
        "hasty_beats_controller": h["reached"] and h["time_s"] < pf["time_s"],
        "safe_beats_controller": s["reached"]
        and s["danger_time_s"] <= pf["danger_time_s"]
        and s["min_danger_distance_m"] > pf["min_danger_distance_m"],
        "safe_beats_its_controller": s["reached"]
        and s["danger_time_s"] <= own["danger_time_s"]
        and s["min_danger_distance_m"] > own["min_danger_distance_m"],
    }


def evaluate_run(run_dir: str | Path, figures: bool = True, selector=None, optimum: str | Path | None = None, tasks: int | None = None,
                 task_seed: int = 0, world: str | Path | None = None, task_optimum: bool = False, progress=None) -> dict:
    """Greedy rollouts of a trained run; writes evaluation.json (and the figures) into the run folder.
    `selector` (see `pmrobot.learn.selection.selector_from`): also one episode driven by it, reported under
    "selector" with the time each behaviour was in charge, and drawn beside the behaviours. `optimum`: a
    file of `pmrobot optimum` to measure the gaps against (default: the shipped one of this world and
    torque box, if any). `tasks`: also that many held-out (start, target) pairs of the world's tasks
    section, under "tasks" (`pmrobot.experiments.evaluation.tasks`; default: 20 for a run trained
    across tasks, else none), drawn with `task_seed`. `world`: evaluate on another world than the one
    trained on (a transfer test; the inputs must have the same layout, as with `env.position_inputs:
    false`), written to evaluation-<world>.json and figures named likewise, beside the run's own.
    `task_optimum`: also each held-out pair's reference optimum (the optimum extra); `progress(k, n)`
    after each held-out pair."""
    run_dir = Path(run_dir)
    if _peer_run(run_dir):
        if selector is not None or tasks or task_optimum:
            raise RunFileError(f"{run_dir}: a stock learner's run drives one objective from the world's start: no selector or held-out tasks")
        from pmrobot.experiments.evaluation.peer_run import evaluate_peer

        return evaluate_peer(run_dir, figures=figures, optimum=optimum, world=world)
    cfg, env, learner = load_learner(run_dir)
    trained_on, suffix = env.world.name, ""
    if world is not None:
        env, suffix = transfer_env(run_dir, cfg, env, world), f"-{load_world(world).name}"
    reference = optimum_for(env.world, cfg.env, optimum)
    episodes = evaluate_greedy(env, learner, record=figures)
    behaviours = {ep.behaviour: episode_metrics(ep) for ep in episodes}
    behaviours.update({PREFIX + b: m for b, m in best_constants(env, cfg.env.qnet_torque_bound, cfg.learner.grid_size, episode_metrics).items()})
    selected = None
    if selector is not None:
        from pmrobot.learn.policy import Policy
        from pmrobot.learn.rollouts import run_policy
        from pmrobot.learn.selection import selector_from

        chosen = selector_from(selector)
        selected = run_policy(env, Policy(learner, chosen, cfg, env.world), record=figures)
    result = {
        "physics": certificate_of(run_dir),
        "world": env.world.name,
        "trained_on": trained_on,
        "run": str(run_dir),
        "recipe": cfg.recipe,
        "seed": cfg.seed,
        "cross_criticism": cfg.learner.cross_criticism,
        "learner": cfg.learner.kind,
        "trials": cfg.trials,
        "behaviours": behaviours,
        "orderings": {},
        "learning_margins": {k: round(v, 6) for k, v in learning_margins(behaviours).items()},
        "optimum": None,
    }
    best = summary(reference) if reference is not None else None
    result["orderings"] = {**orderings(behaviours), **learning_claims(behaviours, best)}
    result["bar_halves"] = bar_halves(result["orderings"])
    result["room_closed"] = room_closed(behaviours, best)
    if reference is not None:
        result["optimum"] = {"source": reference["source"], **best}
        result["optimum_gaps"] = gaps(behaviours, best)
        result["beats_optimum"] = beaten(result["optimum_gaps"])
    if selected is not None:
        result["selector"] = {"name": selected.behaviour, "kind": type(chosen).__name__.lower(), **episode_metrics(selected)}
    if tasks is None:
        tasks = DEFAULT_TASKS if cfg.env.tasks else 0
    recorded = []
    if tasks:
        if env.base_world.tasks is None:
            raise RunFileError(f"{run_dir / 'world.yaml'}: the world has no tasks section, so it has no held-out tasks to evaluate (docs/tasks.md)")
        result["tasks"], recorded = evaluate_tasks(env, learner, cfg, tasks, task_seed, record=figures, metrics=episode_metrics, orderings=orderings,
                                                   with_optimum=task_optimum, progress=progress)
    atomic_write_text(run_dir / f"evaluation{suffix}.json", json.dumps(result, indent=2) + "\n")
    if recorded:
        plot_task_routes(env.base_world, result["tasks"]["pairs"], recorded, run_dir / f"task-routes{suffix}.png")
    if figures:
        from pmrobot.experiments.media.plots import plot_learning_curves, plot_torques, plot_trajectories

        plot_trajectories(env.base_world, episodes + ([selected] if selected is not None else []), run_dir / f"trajectories{suffix}.png")
        plot_torques(episodes, run_dir / f"torques{suffix}.png")
        if (run_dir / "evals.csv").exists() and not suffix:
            pf_returns = behaviours["potential_field"]["returns"]
            plot_learning_curves(read_csv(run_dir / "evals.csv"), read_csv(run_dir / "metrics.csv"), pf_returns, run_dir / "learning_curves.png")
    return result


def _peer_run(run_dir: Path) -> bool:
    """Whether the run folder is a stock learner's (its config.yaml has a peer section)."""
    from pmrobot.learn.config import load_config

    return (run_dir / "config.yaml").exists() and load_config(run_dir / "config.yaml").peer.algo != "none"


def format_evaluation(result: dict) -> str:
    width = max(16, *(len(name) + 1 for name in result["behaviours"]))
    head = f"{'behaviour':<{width}}{'reached':>8}{'time [s]':>10}{'energy':>9}{'danger [s]':>11}{'min d_da [m]':>13}{'collisions':>11}{'path [m]':>9}{'top u_q':>8}"
    rows = [head]
    def row(name: str, m: dict) -> str:
        return (
            f"{name:<{width}}{'yes' if m['reached'] else 'no':>8}{m['time_s']:>10.1f}{significant(m['energy']):>9}{m['danger_time_s']:>11.1f}"
            f"{m['min_danger_distance_m']:>13.2f}{m['collisions']:>11d}{m['path_length_m']:>9.2f}"
            + (f"{m['top_action_share']:>8.0%}" if "top_action_share" in m else f"{'-':>8}")
        )

    rows += [row(name, m) for name, m in result["behaviours"].items()]
    m = result.get("selector")
    if m is not None:
        rows.append(row("selector", m))
        charge = ", ".join(f"{name} {seconds:.1f} s" for name, seconds in m["in_charge_s"].items())
        rows.append(f"  {m['name']} ({m['kind']}): in charge {charge}; {m['switches']} switch{'es' if m['switches'] != 1 else ''}")
    rows.append("")
    rows += [f"{'yes' if ok else 'NO ':>3}  {claim.replace('_', ' ')}" for claim, ok in result["orderings"].items()]
    lm = result.get("learning_margins")
    if lm:
        pairs = ", ".join(f"{b} {result['behaviours'][PREFIX + b]['u_q']}" for b in OBJECTIVES if PREFIX + b in result["behaviours"])
        def said(x: float, unit: str, better: str, worse: str, digits: int = 1) -> str:
            return f"{abs(x):.{digits}f}{unit} {better if x >= 0 else worse}"

        parts = [
            f"energy uses {said(lm['energy_over_constant_pct'], ' %', 'less', 'more')}" if lm["energy_over_constant_pct"] == lm["energy_over_constant_pct"] else None,
            f"hasty takes {said(lm['hasty_over_constant_s'], ' s', 'less', 'more')}" if lm["hasty_over_constant_s"] == lm["hasty_over_constant_s"] else None,
            f"safe passes {said(lm['safe_over_constant_m'], ' m', 'farther from', 'nearer to', 2)} danger and spends "
            f"{said(lm['safe_danger_time_saved_s'], ' s', 'less', 'more')} in it" if lm["safe_over_constant_m"] == lm["safe_over_constant_m"] else None,
        ]  # NaN (not evaluated: a stock learner's run has one behaviour) left out
        rows += ["", f"what learning adds over the best constant u_q on the same controller ({pairs}):", "  " + ", ".join(p for p in parts if p)]
    closed = result.get("room_closed")
    if closed:
        rows += ["", "share of the room from the best constant to the reference optimum closed (0: the constant, 1: the optimum): " + ", ".join(
            f"{b} {'-' if v is None else f'{v:+.2f}'}" for b, v in closed.items())]
    halves = result.get("bar_halves")
    if halves:
        rows.append("the bar (beats its constant by the margin, or within the margin of the optimum): " + ", ".join(f"{b} {h}" for b, h in halves.items()))
    rows += ["", *format_gaps(result)]
    if result.get("tasks"):
        rows += ["", *format_tasks(result["tasks"])]
    cert = result.get("physics")
    rows += ["", certificate_line(cert) if cert else "physics: no certificate in this run folder (trained before runs kept one)"]
    return "\n".join(rows)


def significant(x: float, digits: int = 4) -> str:
    """`x` to `digits` significant figures, trailing zeros kept: 0.6960 beside 0.3751, not 0.696."""
    text = f"{x:#.{digits}g}"
    return text.rstrip(".") if "e" not in text else text


def format_gaps(result: dict) -> list[str]:
    """The rows' gaps to the reference optimum, or how to get one."""
    opt = result.get("optimum")
    if not opt:
        return ["no reference optimum for this world and torque box: pmrobot optimum WORLD --config CONFIG -o FILE.json, then evaluate --optimum FILE.json"]
    said = [f"least energy {opt['energy']['energy']:.4g}" if "energy" in opt else None, f"least time {opt['hasty']['time_s']:.1f} s" if "hasty" in opt else None,
            f"farthest from danger {opt['safe']['min_danger_distance_m']:.2f} m" if "safe" in opt else None]
    width = max(16, *(len(name) + 1 for name in result["optimum_gaps"]))
    lines = [
        f"gap to the reference optimum ({opt['source']}: {', '.join(x for x in said if x)}):",
        f"{'':<{width}}{'energy above':>14}{'time above':>12}{'nearer danger':>15}",
    ]
    for name, g in result["optimum_gaps"].items():
        cells = [f"{g[k]:+.1f} %" if k in g else "-" for k in ("energy_pct", "time_pct")] + [f"{g['safe_distance_m']:+.2f} m" if "safe_distance_m" in g else "-"]
        lines.append(f"{name:<{width}}{cells[0]:>14}{cells[1]:>12}{cells[2]:>15}")
    if result.get("beats_optimum"):
        lines.append(f"BEATS THE OPTIMUM beyond its tolerance (a bug in one of the two): {'; '.join(result['beats_optimum'])}")
    return lines
