"""`pmrobot evaluate` and `pmrobot compare`: greedy rollouts, the paper's orderings, figures, tables."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .files import atomic_write_text
from .rewards import OBJECTIVES
from .training import METRIC_FIELDS, Episode, evaluate_greedy, load_learner, read_csv

BEHAVIOURS = (*OBJECTIVES, "potential_field")


def episode_metrics(ep: Episode) -> dict:
    out = {name: getattr(ep, name) for name in METRIC_FIELDS}
    out["reached"] = bool(ep.reached)
    out["collisions"] = int(ep.collisions)
    out["returns"] = {o: float(r) for o, r in zip(OBJECTIVES, ep.returns)}
    return {k: (round(v, 6) if isinstance(v, float) else v) for k, v in out.items()}


def orderings(b: dict[str, dict]) -> dict[str, bool]:
    """The paper's claims (docs/results.md) on one evaluation's metrics."""
    e, h, s, pf = b["energy"], b["hasty"], b["safe"], b["potential_field"]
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
    }


def evaluate_run(run_dir: str | Path, figures: bool = True) -> dict:
    """Greedy rollouts of a trained run; writes evaluation.json (and the figures) into the run folder."""
    run_dir = Path(run_dir)
    cfg, env, learner = load_learner(run_dir)
    episodes = evaluate_greedy(env, learner, record=figures)
    behaviours = {ep.behaviour: episode_metrics(ep) for ep in episodes}
    result = {
        "world": env.world.name,
        "run": str(run_dir),
        "recipe": cfg.recipe,
        "seed": cfg.seed,
        "cross_criticism": cfg.learner.cross_criticism,
        "trials": cfg.trials,
        "behaviours": behaviours,
        "orderings": orderings(behaviours),
    }
    atomic_write_text(run_dir / "evaluation.json", json.dumps(result, indent=2) + "\n")
    if figures:
        from .plots import plot_learning_curves, plot_torques, plot_trajectories

        plot_trajectories(env.world, episodes, run_dir / "trajectories.png")
        plot_torques(episodes, run_dir / "torques.png")
        if (run_dir / "evals.csv").exists():
            pf_returns = behaviours["potential_field"]["returns"]
            plot_learning_curves(read_csv(run_dir / "evals.csv"), read_csv(run_dir / "metrics.csv"), pf_returns, run_dir / "learning_curves.png")
    return result


def format_evaluation(result: dict) -> str:
    head = f"{'behaviour':<16}{'reached':>8}{'time [s]':>10}{'energy':>9}{'danger [s]':>11}{'min d_da [m]':>13}{'collisions':>11}{'path [m]':>9}"
    rows = [head]
    for name in BEHAVIOURS:
        m = result["behaviours"][name]
        rows.append(
            f"{name:<16}{'yes' if m['reached'] else 'no':>8}{m['time_s']:>10.1f}{m['energy']:>9.4f}{m['danger_time_s']:>11.1f}"
            f"{m['min_danger_distance_m']:>13.2f}{m['collisions']:>11d}{m['path_length_m']:>9.2f}"
        )
    rows.append("")
    rows += [f"{'yes' if ok else 'NO ':>3}  {claim.replace('_', ' ')}" for claim, ok in result["orderings"].items()]
    return "\n".join(rows)


# -- several runs -------------------------------------------------------------------------------


THRESHOLD_FRACTION = 0.8
"""trials to threshold: the first evaluation at which a behaviour's greedy return on its own objective
has come this fraction of the way from the potential field's return to the final level (the mean over
all compared runs of the last 200 trials' evaluations)"""


def trials_to_threshold(evals: list[dict], objective: str, threshold: float) -> int | None:
    """First evaluated trial at which behaviour `objective`'s greedy return on its own objective is at
    least `threshold`, or None if never."""
    for row in evals:
        if row["behaviour"] == objective and float(row[f"return_{objective}"]) >= threshold:
            return int(row["trial"])
    return None


def final_level(evals: list[dict], objective: str, trials: int, window: int = 200) -> float | None:
    own = [float(r[f"return_{objective}"]) for r in evals if r["behaviour"] == objective and int(r["trial"]) > trials - window]
    return float(np.mean(own)) if own else None


def _mean_std(values: list[float]) -> str:
    if not values:
        return "n/a"
    a = np.asarray(values, dtype=float)
    std = a.std(ddof=1) if len(a) > 1 else 0.0
    return f"{a.mean():.3g} ± {0.0 if std <= 1e-9 * abs(a.mean()) else std:.2g}"  # equal values: 0, not rounding noise


def median_trials(values: list[int | None]) -> str:
    """The median over seeds of trials to threshold, a seed that never reaches it counting as later
    than any that does; 'never' if the median seed never does."""
    ordered = sorted(values, key=lambda v: math.inf if v is None else v)
    n = len(ordered)
    if not n:
        return "n/a"
    middle = ordered[(n - 1) // 2 : n // 2 + 1]
    if any(v is None for v in middle):
        return "never"
    return f"{float(np.mean(middle)):g}"


def _recipe_group(result: dict) -> str:
    return f"{result['recipe']}{'' if result['cross_criticism'] else ' (no cross-criticism)'}"


def compare_runs(run_dirs: list[str | Path], group_of=_recipe_group) -> dict:
    """Evaluations of several runs (evaluated now where evaluation.json is missing), grouped by
    `group_of(result)` (default: recipe and cross-criticism): metrics, orderings held per seed, each
    run's final level per objective, and trials to threshold (the thresholds shared by all the runs given)."""
    loaded = []
    for run_dir in map(Path, run_dirs):
        path = run_dir / "evaluation.json"
        result = json.loads(path.read_text()) if path.exists() else evaluate_run(run_dir, figures=False)
        result["run"] = str(run_dir)  # where it is now, for the curves
        evals = read_csv(run_dir / "evals.csv") if (run_dir / "evals.csv").exists() else []
        result["final_levels"] = {o: final_level(evals, o, result["trials"]) for o in OBJECTIVES}
        loaded.append((result, evals))
    thresholds = {}
    for o in OBJECTIVES:
        finals = [f for r, _ in loaded if (f := r["final_levels"][o]) is not None]
        controller = float(np.mean([r["behaviours"]["potential_field"]["returns"][o] for r, _ in loaded]))
        thresholds[o] = controller + THRESHOLD_FRACTION * (float(np.mean(finals)) - controller) if finals else None
    groups: dict[str, list[dict]] = {}
    for result, evals in loaded:
        result["thresholds"] = thresholds
        result["trials_to_threshold"] = {
            o: None if thresholds[o] is None else trials_to_threshold(evals, o, thresholds[o]) for o in OBJECTIVES
        }
        groups.setdefault(group_of(result), []).append(result)
    return groups


def format_comparison(groups: dict[str, list[dict]]) -> str:
    lines = []
    for key, results in groups.items():
        n = len(results)
        lines += [f"### {key}: {n} run{'s' if n != 1 else ''} (seeds {', '.join(str(r['seed']) for r in results)})", ""]
        lines += ["| behaviour | reached | time [s] | energy | danger time [s] | min danger distance [m] | collisions |", "|---|---|---|---|---|---|---|"]
        for b in BEHAVIOURS:
            ms = [r["behaviours"][b] for r in results]
            lines.append(
                f"| {b} | {sum(m['reached'] for m in ms)}/{n} | {_mean_std([m['time_s'] for m in ms])} | {_mean_std([m['energy'] for m in ms])} | "
                f"{_mean_std([m['danger_time_s'] for m in ms])} | {_mean_std([m['min_danger_distance_m'] for m in ms])} | "
                f"{_mean_std([m['collisions'] for m in ms])} |"
            )
        lines += ["", "| claim | seeds where it holds |", "|---|---|"]
        for claim in results[0]["orderings"]:
            lines.append(f"| {claim.replace('_', ' ')} | {sum(r['orderings'][claim] for r in results)}/{n} |")
        lines += [
            "",
            "| objective | threshold (return) | trials until the greedy behaviour's own return first reaches it, per seed |",
            "|---|---|---|",
        ]
        for o in OBJECTIVES:
            values = [r["trials_to_threshold"][o] for r in results]
            reached = [v for v in values if v is not None]
            shown = ", ".join("never" if v is None else str(v) for v in values)
            median = f"median {median_trials(values)}"
            threshold = results[0]["thresholds"][o]
            lines.append(f"| {o} | {'n/a' if threshold is None else f'{threshold:.1f}'} | {shown} ({median}; {len(reached)}/{n} reach it) |")
        lines.append("")
    lines.append(
        f"Threshold: {THRESHOLD_FRACTION:.0%} of the way from the potential field's return to the final level "
        "(mean over all runs compared of the greedy evaluations in the last 200 trials)."
    )
    return "\n".join(lines)


T_975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
         2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)
"""Student's t 97.5 % quantiles for 1-30 degrees of freedom (the normal 1.96 beyond)"""


def ci95(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """Half-width of the 95 % confidence interval of the mean (Student's t); 0 for one value."""
    n = values.shape[axis]
    if n < 2:
        return np.zeros_like(values.mean(axis))
    t = T_975[n - 2] if n - 1 <= len(T_975) else 1.96
    return t * values.std(axis, ddof=1) / np.sqrt(n)


def mean_curves(groups: dict[str, list[dict]], interval: str = "std") -> dict[str, dict[str, tuple[np.ndarray, ...]]]:
    """Per group and objective: (trials, mean, low, high) of the greedy behaviour's own return across
    runs; the band is mean ± std (`interval` 'std') or the 95 % confidence interval of the mean ('ci95')."""
    out = {}
    for key, results in groups.items():
        out[key] = {}
        for o in OBJECTIVES:
            series = []
            for r in results:
                rows = [row for row in read_csv(Path(r["run"]) / "evals.csv") if row["behaviour"] == o]
                series.append((np.array([int(row["trial"]) for row in rows]), np.array([float(row[f"return_{o}"]) for row in rows])))
            length = min(len(t) for t, _ in series)
            values = np.stack([v[:length] for _, v in series])
            mean = values.mean(0)
            half = ci95(values) if interval == "ci95" else values.std(0)
            out[key][o] = (series[0][0][:length], mean, mean - half, mean + half)
    return out
