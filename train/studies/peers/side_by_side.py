"""Issue 41's side by side: every complete cell of the given sweep folders, grouped by world, through
`pmrobot compare --by-steps` (the table at matched budgets and the curves against environment steps),
and one summary table over the worlds: per world and objective, the vector Q-net's last snapshot and
each stock learner's, last and at the Q-net's budget, as absolute figures, arrivals and the share of
the room from the best constant to the optimum closed (mean ± 95 % CI, n). Writes side-by-side.md and
steps-<world>.png into the output folder.

    python train/studies/peers/side_by_side.py SWEEP_DIR... -o train/results/peers
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.campaigns.by_steps import OWN, at_budget, matched_table, plot_step_curves, total_steps
from pmrobot.experiments.campaigns.runstats import compare_runs
from pmrobot.experiments.evaluation.claims import PREFIX, room_closed
from pmrobot.experiments.evaluation.stats import ci95
from pmrobot.files.atomic import atomic_write_text


def cells(sweeps: list[Path]) -> dict[str, list[Path]]:
    """Complete cells (evaluation.json written) by world."""
    out: dict[str, list[Path]] = {}
    for sweep in sweeps:
        for cell in sorted((sweep / "cells").iterdir()):
            if (cell / "evaluation.json").exists() and (cell / "model.pt").exists():
                out.setdefault(json.loads((cell / "evaluation.json").read_text())["world"], []).append(cell)
    return out


def _mean_ci(values: list[float], fmt: str) -> str:
    """'mean ± the 95 % CI's half-width' (Student t; the mean alone for one value)."""
    a = np.asarray(values, dtype=float)
    if not len(a):
        return "-"
    return f"{fmt.format(a.mean())} ± {fmt.replace('+', '').format(float(ci95(a)) if len(a) > 1 else 0.0)}"


def summary_cell(pairs: list[tuple[dict, dict]], objective: str, optimum: dict | None) -> str:
    """'figure ± CI; arrive k/n; room ± CI (n)' over (metrics, constant) pairs."""
    key, _, fmt = OWN[objective]
    arrived = [(m, c) for m, c in pairs if m["reached"]]
    rooms = [r for m, c in arrived if (r := room_closed({objective: m, PREFIX + objective: c}, optimum).get(objective)) is not None]
    contacts = sum(m["collisions"] for m, _ in pairs)
    return (f"{_mean_ci([m[key] for m, _ in arrived], fmt)}; {len(arrived)}/{len(pairs)} arrive"
            f"{f', {contacts} contacts' if contacts else ''}; room {_mean_ci(rooms, '{:+.2f}')} (n={len(rooms)})")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweeps", nargs="+", type=Path)
    parser.add_argument("-o", "--out", type=Path, required=True)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    by_world = cells(args.sweeps)
    summary = ["| world | objective | best constant | optimum | ours, last snapshot | " + " | ".join(
        f"{name}, {when}" for name in ("PPO", "DQN") for when in ("last", "at our budget")) + " |", "|" + "---|" * 9]
    sections = []
    for world, runs in by_world.items():
        groups = compare_runs(runs)
        ours = [r for rs in groups.values() for r in rs if not r.get("peer")]
        budget = float(np.mean([total_steps(r) for r in ours])) if ours else None
        sections += [f"### {world}", "", *matched_table(groups), "", f"![{world}](steps-{world}.png)", ""]
        plot_step_curves(groups, args.out / f"steps-{world}.png")
        for objective in OBJECTIVES:
            results = [r for rs in groups.values() for r in rs if objective in r["behaviours"]]
            if not results:
                continue
            key, _, fmt = OWN[objective]
            constant = results[0]["behaviours"][PREFIX + objective]
            optimum = results[0].get("optimum") or {}
            best = {objective: optimum[objective]} if objective in optimum else None
            row = [world, objective, fmt.format(constant[key]), fmt.format(optimum[objective][key]) if objective in optimum else "-"]
            row.append(summary_cell([(r["behaviours"][objective], r["behaviours"][PREFIX + objective]) for r in ours], objective, best) if ours else "-")
            for algo in ("ppo", "dqn"):
                peers = [r for r in results if (r.get("peer") or {}).get("algo") == algo]
                row.append(summary_cell([(r["behaviours"][objective], r["behaviours"][PREFIX + objective]) for r in peers], objective, best)
                           if peers else "-")
                matched = [(at_budget(r, objective, budget), r["behaviours"][PREFIX + objective]) for r in peers] if budget else []
                row.append(summary_cell([(m, c) for (_, m), c in ((a, c) for a, c in matched if a is not None)], objective, best) if matched else "-")
            summary.append("| " + " | ".join(row) + " |")
    text = ["# A stock learner beside ours at equal environment steps (issue 41)", "",
            "Made by `python train/studies/peers/side_by_side.py " + " ".join(map(str, args.sweeps)) + f" -o {args.out}` "
            "(train/studies/peers/README.md). `train/learned.yaml` as it is, 1000 trials (all three behaviours from the same steps), "
            "beside Stable-Baselines3's PPO and DQN at their defaults on each objective's reward alone, 200,000 environment steps, the same "
            "environment, controller and torque grid; fresh seeds 80-84; last snapshots. Each figure is mean ± 95 % CI (Student t) over the seeds that "
            "arrive (energy, time [s], least distance from danger [m]); 'room': the share of the room from the best constant torque pair "
            "(the same for every learner of a world) to the reference optimum closed, 0 the constant, 1 the optimum, over the seeds that "
            "arrive where the constant leaves room. 'At our budget': the stock learner's greedy route at its last evaluation (every 10,000 "
            "steps) within the mean of our runs' training steps on that world.", "", *summary, "", "## Per world", "",
            "Each world's tables are `pmrobot compare --by-steps`'s: mean ± std over the seeds (n in brackets); its figure, every "
            "behaviour's greedy score against the environment steps its learner trained (ours: the run's total, all three together).", "",
            *sections]
    atomic_write_text(args.out / "side-by-side.md", "\n".join(text) + "\n")
    print(args.out / "side-by-side.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
