"""Cross-criticism on and off, read as trials to threshold with 95 % intervals: per group of runs
(recipe and cross-criticism, as `pmrobot compare` groups them) and objective, the mean over seeds of
the first evaluated trial at which the greedy behaviour's own return reaches the threshold that
`pmrobot compare` sets over all the runs given (80 % of the way from the controller alone's return to
the final level), with its 95 % t interval and n; a seed that never reaches it is counted at the trial
budget, and how many did is said. Then the mean of each behaviour's own greedy return over every
evaluation of the run (the area under its learning curve over the trials), the differences of the
means between the two groups with their intervals (Welch), and the last snapshots' margins over the
best constants.

    python train/studies/side-by-side/thresholds.py RUN_DIR...
"""

from __future__ import annotations

import sys

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.campaigns.runstats import compare_runs
from pmrobot.experiments.evaluation.claims import learning_margins
from pmrobot.experiments.evaluation.stats import ci95
from pmrobot.learn.runfolder import read_csv


def interval(values: list[float], digits: int = 0) -> str:
    a = np.asarray(values, dtype=float)
    return f"{a.mean():.{digits}f} ± {float(ci95(a)):.{digits}f}" if len(a) > 1 else f"{a.mean():.{digits}f}"


def curve_mean(run: str, objective: str) -> float:
    """The mean of behaviour `objective`'s own greedy return over every evaluation in the run's evals.csv."""
    rows = [r for r in read_csv(f"{run}/evals.csv") if r["behaviour"] == objective]
    return float(np.mean([float(r[f"return_{objective}"]) for r in rows]))


def welch(a: list[float], b: list[float]) -> str:
    """mean(b) - mean(a) with a 95 % interval by Welch's t."""
    from scipy import stats

    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    d, se = b.mean() - a.mean(), np.sqrt(va + vb)
    if se == 0:
        return f"{d:+.0f} ± 0"
    dof = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    return f"{d:+.0f} ± {stats.t.ppf(0.975, dof) * se:.0f}"


def main(runs: list[str]) -> int:
    groups = compare_runs(runs)
    thresholds = next(iter(groups.values()))[0]["thresholds"]
    lines = [
        "| runs | n | " + " | ".join(f"{o}: trials to threshold (reached)" for o in OBJECTIVES) + " |",
        "|---|---|" + "---|" * len(OBJECTIVES),
    ]
    per: dict[str, dict[str, list[float]]] = {}
    for key, results in groups.items():
        cells = []
        for o in OBJECTIVES:
            values = [r["trials_to_threshold"][o] for r in results]
            reached = sum(v is not None for v in values)
            counted = [float(r["trials"] if v is None else v) for v, r in zip(values, results)]
            per.setdefault(key, {})[o] = counted
            cells.append(f"{interval(counted)} ({reached}/{len(values)})")
        lines.append(f"| {key} | {len(results)} | " + " | ".join(cells) + " |")
    lines += ["", "Thresholds (returns): " + ", ".join(f"{o} {thresholds[o]:.3g}" for o in OBJECTIVES) + "."]
    keys = list(groups)
    if len(keys) == 2:
        lines += ["", f"{keys[1]} minus {keys[0]}, trials (mean ± 95 % CI, Welch): "
                  + ", ".join(f"{o} {welch(per[keys[0]][o], per[keys[1]][o])}" for o in OBJECTIVES) + "."]
    lines += ["", "| runs | n | " + " | ".join(f"{o}: mean greedy return over the run" for o in OBJECTIVES) + " |", "|---|---|" + "---|" * len(OBJECTIVES)]
    curves: dict[str, dict[str, list[float]]] = {}
    for key, results in groups.items():
        curves[key] = {o: [curve_mean(r["run"], o) for r in results] for o in OBJECTIVES}
        lines.append(f"| {key} | {len(results)} | " + " | ".join(interval(curves[key][o], 1) for o in OBJECTIVES) + " |")
    if len(keys) == 2:
        lines += ["", f"{keys[1]} minus {keys[0]}, mean greedy return (95 % CI, Welch): "
                  + ", ".join(f"{o} {welch(curves[keys[0]][o], curves[keys[1]][o])}" for o in OBJECTIVES) + "."]
    lines += ["", "| runs | n | energy over its constant [%] | hasty over its constant [s] | safe over its constant [m] |", "|---|---|---|---|---|"]
    for key, results in groups.items():
        margins = [learning_margins(r["behaviours"]) for r in results]
        lines.append(f"| {key} | {len(results)} | " + " | ".join(
            interval([m[k] for m in margins], 2) for k in ("energy_over_constant_pct", "hasty_over_constant_s", "safe_over_constant_m")) + " |")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
