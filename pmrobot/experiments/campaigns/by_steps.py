"""Runs side by side at equal environment steps (`pmrobot compare --by-steps`): the vector Q-net's
runs beside stock learners' (`pmrobot peer`), each behaviour's greedy route scored on its own
objective against the environment steps its learner had trained on, and a table at matched budgets.

A Q-net run's steps are its training trials' steps summed up to each greedy evaluation (all three
behaviours together: every step teaches every objective, which is the paper's point); a stock
learner's are its own (`env_steps` in its evals.csv). Greedy rollouts count for neither. The table
gives, per objective and group, the last snapshot's own score in absolute figures, its margin over
the best constant torque pair on the same controller (the same constant for every group of one
recipe and world), its share of the room from that constant to the reference optimum closed (one
optimum), and for each stock learner the same at the Q-net runs' budget: its greedy route at the
last evaluation within the mean of those runs' total steps. No torch: CSV and JSON only."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.evaluation.claims import PREFIX, by_margin, room_closed
from pmrobot.learn.runfolder import read_csv

OWN = {"energy": ("energy", "energy", "{:.4f}"), "hasty": ("time_s", "time [s]", "{:.2f}"), "safe": ("min_danger_distance_m", "least distance from danger [m]", "{:.2f}")}
"""each objective's own figure of a greedy route, as the claims read it first (safe: its distance; the time in danger is in the table too)"""


def _metrics(row: dict) -> dict:
    """An evals.csv row as the claims read a behaviour's metrics."""
    out = {k: float(row[k]) for k in ("time_s", "energy", "danger_time_s", "min_danger_distance_m")}
    out["reached"], out["collisions"] = bool(int(row["reached"])), int(row["collisions"])
    return out


def step_curve(result: dict, objective: str) -> tuple[np.ndarray, list[dict]]:
    """(environment steps, metrics) of every greedy evaluation of `objective` in one compared run
    (a result of `compare_runs`): a stock learner's own steps, a Q-net run's training steps so far."""
    run = Path(result["run"])
    rows = [r for r in read_csv(run / "evals.csv") if r["behaviour"] == objective]
    if result.get("peer"):
        return np.array([int(r["env_steps"]) for r in rows]), [_metrics(r) for r in rows]
    steps = np.cumsum([0] + [int(t["steps"]) for t in read_csv(run / "metrics.csv")])  # after 0, 1, 2, ... trials
    return np.array([int(steps[min(int(r["trial"]), len(steps) - 1)]) for r in rows]), [_metrics(r) for r in rows]


def total_steps(result: dict) -> int:
    """A run's training steps in all."""
    run = Path(result["run"])
    if result.get("peer"):
        return int(result["peer"]["env_steps"])
    return sum(int(t["steps"]) for t in read_csv(run / "metrics.csv"))


def _spread(values: list[float], fmt: str) -> str:
    a = np.asarray([v for v in values if v is not None and v == v], dtype=float)
    if not len(a):
        return "-"
    std = a.std(ddof=1) if len(a) > 1 else 0.0
    return f"{fmt.format(a.mean())} ± {fmt.replace('+', '').format(std)} (n={len(a)})"


def _margin(objective: str, m: dict, constant: dict) -> float:
    """Over its best constant, positive where better: energy saved [%], time saved [%], extra distance from danger [m]."""
    if objective == "energy":
        return 100 * (constant["energy"] - m["energy"]) / constant["energy"]
    if objective == "hasty":
        return 100 * (constant["time_s"] - m["time_s"]) / constant["time_s"]
    return m["min_danger_distance_m"] - constant["min_danger_distance_m"]


def _row(name: str, objective: str, ms: list[dict], constants: list[dict], optimum: dict | None, budget: str) -> str:
    key, _, fmt = OWN[objective]
    arrived = [(m, c) for m, c in zip(ms, constants) if m["reached"]]
    rooms = [room_closed({objective: m, PREFIX + objective: c}, None if optimum is None else {objective: optimum}).get(objective) for m, c in arrived]
    counted = sum(by_margin(objective, m, c) for m, c in arrived)
    return (f"| {name} | {budget} | {len(arrived)}/{len(ms)} | {_spread([m[key] for m, _ in arrived], fmt)} | "
            f"{_spread([m['danger_time_s'] for m, _ in arrived], '{:.1f}')} | {sum(m['collisions'] for m in ms)} | "
            f"{_spread([_margin(objective, m, c) for m, c in arrived], '{:+.2f}')} | {counted}/{len(ms)} | {_spread(rooms, '{:+.2f}')} |")


def at_budget(result: dict, objective: str, budget: float) -> tuple[int, dict] | None:
    """A run's greedy route at the last evaluation within `budget` environment steps: (its steps, metrics)."""
    steps, ms = step_curve(result, objective)
    within = [i for i, s in enumerate(steps) if s <= budget]
    return (int(steps[within[-1]]), ms[within[-1]]) if within else None


def matched_table(groups: dict[str, list[dict]]) -> list[str]:
    """Markdown: per objective, each group's last snapshot and, for stock learners, their route at
    the Q-net runs' mean budget, in absolute figures, over the best constant and to the optimum."""
    ours = [r for rs in groups.values() for r in rs if not r.get("peer")]
    budget = float(np.mean([total_steps(r) for r in ours])) if ours else None
    lines = []
    for objective in OBJECTIVES:
        learners = {g: rs for g, rs in groups.items() if any(objective in r["behaviours"] for r in rs)}
        if not learners:
            continue
        key, title, fmt = OWN[objective]
        first = next(iter(learners.values()))[0]
        constant, optimum = first["behaviours"][PREFIX + objective], (first.get("optimum") or {})
        said = f"best constant {fmt.format(constant[key])}" + (f", optimum {fmt.format(optimum[objective][key])}" if objective in optimum else "")
        lines += [f"#### {objective}: {title} ({said})", "",
                  f"| learner | environment steps | arrive | {title} | time in danger [s] | contacts | over its best constant "
                  f"[{'m' if objective == 'safe' else '%'}] | by the margin | share of the room closed |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for group, rs in learners.items():
            rs = [r for r in rs if objective in r["behaviours"]]
            constants = [r["behaviours"][PREFIX + objective] for r in rs]
            steps = [total_steps(r) for r in rs]
            lines.append(_row(group, objective, [r["behaviours"][objective] for r in rs], constants, optimum.get(objective),
                              f"{np.mean(steps):,.0f} (last)"))
            if rs[0].get("peer") and budget is not None and max(steps) > budget:
                matched = [at_budget(r, objective, budget) for r in rs]
                kept = [(m, c) for m, c in zip(matched, constants) if m is not None]
                if kept:
                    lines.append(_row(group, objective, [m for (_, m), _ in kept], [c for _, c in kept], optimum.get(objective),
                                      f"{np.mean([s for (s, _), _ in kept]):,.0f} (our learner's budget)"))
        lines.append("")
    if budget is not None:
        lines.append(f"Our learner's budget: the mean of its runs' training steps, {budget:,.0f} (n={len(ours)}), all three behaviours together; "
                     "a stock learner's row at that budget is its greedy route at its last evaluation within it.")
    return lines


def step_curves(groups: dict[str, list[dict]]) -> dict[str, dict[str, list[tuple[np.ndarray, np.ndarray]]]]:
    """{objective: {group: [(steps, own figure) per run]}} for `plot_step_curves`."""
    out: dict[str, dict[str, list]] = {}
    for group, rs in groups.items():
        for objective in OBJECTIVES:
            key = OWN[objective][0]
            for r in rs:
                if objective in r["behaviours"]:
                    steps, ms = step_curve(r, objective)
                    out.setdefault(objective, {}).setdefault(group, []).append((steps, np.array([m[key] for m in ms])))
    return out


def plot_step_curves(groups: dict[str, list[dict]], path: str | Path) -> None:
    """The figure of `step_curves`, with each objective's best constant and reference optimum."""
    from pmrobot.experiments.media.plots import plot_step_curves as draw

    first = next(r for rs in groups.values() for r in rs)
    lines = {}
    for objective in OBJECTIVES:
        key = OWN[objective][0]
        constant = next((r["behaviours"][PREFIX + objective] for rs in groups.values() for r in rs if PREFIX + objective in r["behaviours"]), None)
        optimum = (first.get("optimum") or {}).get(objective)
        lines[objective] = (None if constant is None else constant[key], None if optimum is None else optimum.get(key))
    draw(step_curves(groups), {o: OWN[o][1] for o in OBJECTIVES}, lines, first["world"], path)
