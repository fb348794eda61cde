"""Statistics across runs, from the files runs leave (evaluation.json, evals.csv): comparisons,
trials to threshold, learning curves with confidence bands. No torch: `pmrobot compare`, `report` and
`sweep --list` read CSV and JSON only (a run without evaluation.json is evaluated first, with torch)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import yaml

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.evaluation.stats import ci95
from pmrobot.learn.runfolder import read_csv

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
    if result.get("peer"):  # a stock learner's run (pmrobot peer)
        return f"{result['recipe']} · {result['peer']['name']} (Stable-Baselines3)"
    learner = " · actor-critic" if result.get("learner") == "actor_critic" else ""  # the Q-net learners' labels are as they were
    return f"{result['recipe']}{learner}{'' if result['cross_criticism'] else ' (no cross-criticism)'}"


def compare_runs(run_dirs: list[str | Path], group_of=_recipe_group) -> dict:
    """Evaluations of several runs (evaluated now where evaluation.json is missing), grouped by
    `group_of(result)` (default: recipe and cross-criticism): metrics, orderings held per seed, each
    run's final level per objective, and trials to threshold (the thresholds shared by all the runs given)."""
    loaded = []
    for run_dir in map(Path, run_dirs):
        path = run_dir / "evaluation.json"
        if path.exists():
            result = json.loads(path.read_text())
        else:  # only then torch: a run to evaluate first
            from pmrobot.experiments.evaluation.run import evaluate_run

            result = evaluate_run(run_dir, figures=False)
        result["run"] = str(run_dir)  # where it is now, for the curves
        if "learner" not in result and (run_dir / "config.yaml").exists():  # evaluated before evaluation.json named its learner
            config = yaml.safe_load((run_dir / "config.yaml").read_text(encoding="utf-8"))
            learner = config.get("learner") if isinstance(config, dict) else None
            result["learner"] = learner.get("kind", "online") if isinstance(learner, dict) else "online"
        if result.get("optimum") is None:  # evaluated before the optimum existed, or without a match
            from pmrobot.experiments.optimum.gaps import optimum_of_run

            result["optimum"] = optimum_of_run(run_dir)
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


def held_count(results: list[dict], claim: str) -> str:
    """'k/n': the evaluations where `claim` holds, of those that check it (older evaluation.json files
    lack the newer claims); 'n/a' if none does."""
    checked = [r["orderings"][claim] for r in results if claim in r["orderings"]]
    return f"{sum(checked)}/{len(checked)}" if checked else "n/a"


def _top_action(ms: list[dict]) -> str:
    """The share of steps at the Q-net's most common torque pair, in percent: min-max over the runs,
    and how many runs drove one pair throughout (evaluations made before it was measured, and the
    controller alone, have none: '-')."""
    shares = [m["top_action_share"] for m in ms if "top_action_share" in m]
    if not shares:
        return "-"
    low, high, one = 100 * min(shares), 100 * max(shares), sum(share == 1.0 for share in shares)
    span = f"{low:.0f}" if round(low) == round(high) else f"{low:.0f}-{high:.0f}"
    return f"{span} ({one}/{len(shares)} one pair)"


def format_comparison(groups: dict[str, list[dict]]) -> str:
    lines = []
    for key, results in groups.items():
        n = len(results)
        lines += [f"### {key}: {n} run{'s' if n != 1 else ''} (seeds {', '.join(str(r['seed']) for r in results)})", ""]
        lines += [
            "| behaviour | reached | time [s] | energy | danger time [s] | min danger distance [m] | collisions | top u_q [%] |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for b in dict.fromkeys(b for r in results for b in r["behaviours"]):  # and potential_field_safe where evaluated
            ms = [r["behaviours"][b] for r in results if b in r["behaviours"]]
            lines.append(
                f"| {b} | {sum(m['reached'] for m in ms)}/{len(ms)} | {_mean_std([m['time_s'] for m in ms])} | {_mean_std([m['energy'] for m in ms])} | "
                f"{_mean_std([m['danger_time_s'] for m in ms])} | {_mean_std([m['min_danger_distance_m'] for m in ms])} | "
                f"{_mean_std([m['collisions'] for m in ms])} | {_top_action(ms)} |"
            )
        optimum = results[0].get("optimum")
        if optimum and all(r.get("optimum") == optimum for r in results):
            for o in OBJECTIVES:
                if o in optimum:
                    m = optimum[o]
                    lines.append(
                        f"| optimum: {o} | {'1/1' if m['reached'] else '0/1'} | {m['time_s']:.2f} | {m['energy']:.4g} | {m['danger_time_s']:.2f} | "
                        f"{'-' if m['min_danger_distance_m'] is None else format(m['min_danger_distance_m'], '.2f')} | {m['collisions']} | - |"
                    )
        closed = [r.get("room_closed") or {} for r in results]
        if any(closed):
            lines += ["", "| behaviour | share of the room from its best constant to the optimum closed (0: the constant, 1: the optimum) |", "|---|---|"]
            for o in OBJECTIVES:
                if any(o in c for c in closed):
                    values = [c[o] for c in closed if c.get(o) is not None]
                    lines.append(f"| {o} | {_mean_std(values)} (n={len(values)}) |")
        lines += ["", "| claim | seeds where it holds |", "|---|---|"]
        for claim in dict.fromkeys(c for r in results for c in r["orderings"]):
            lines.append(f"| {claim.replace('_', ' ')} | {held_count(results, claim)} |")
        lines += [
            "",
            "| objective | threshold (return) | trials (a stock learner's: training episodes) until the greedy behaviour's own return first reaches it, per seed |",
            "|---|---|---|",
        ]
        for o in OBJECTIVES:
            if not any(o in r["behaviours"] for r in results):  # stock learners of other objectives
                continue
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
            if not length:  # stock learners of other objectives
                continue
            values = np.stack([v[:length] for _, v in series])
            mean = values.mean(0)
            half = ci95(values) if interval == "ci95" else values.std(0)
            out[key][o] = (series[0][0][:length], mean, mean - half, mean + half)
    return out
