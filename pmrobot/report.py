"""`pmrobot report SWEEP_DIR`: a sweep's cells aggregated per arm — learning curves with 95 %
confidence bands across seeds, the paper's orderings per seed, and the ablation table (trials to
threshold, final returns) — as PNGs and one Markdown file, written into the sweep folder."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .evaluation import ci95, compare_runs, format_comparison, mean_curves, median_trials
from .files import atomic_write_text
from .rewards import OBJECTIVES


class ReportError(Exception):
    pass


def ablation_table(groups: dict[str, list[dict]]) -> list[str]:
    """Per arm and objective: trials to threshold (median over seeds, never counting as latest; seeds
    that reach it) and the final greedy return (mean ± 95 % CI of each seed's mean over the last 200 trials)."""
    head = "| arm | seeds | " + " | ".join(f"{o}: trials to threshold | {o}: final return" for o in OBJECTIVES) + " |"
    lines = [head, "|" + "---|" * (2 + 2 * len(OBJECTIVES))]
    for arm, results in groups.items():
        cells = [arm, str(len(results))]
        for o in OBJECTIVES:
            values = [r["trials_to_threshold"][o] for r in results]
            reached = [v for v in values if v is not None]
            cells.append(f"{median_trials(values)} ({len(reached)}/{len(values)} reach it)")
            f = np.array([r["final_levels"][o] for r in results if r["final_levels"][o] is not None])
            cells.append(f"{f.mean():.1f} ± {float(ci95(f)):.1f}" if len(f) else "n/a")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def report(sweep_dir: str | Path) -> Path:
    """Write report.md, curves-<family>.png and thresholds-<family>.png into the sweep folder; returns report.md."""
    from .plots import plot_group_curves, plot_thresholds

    sweep_dir = Path(sweep_dir)
    manifest_path = sweep_dir / "sweep.json"
    if not manifest_path.exists():
        raise ReportError(f"{sweep_dir} is not a sweep folder (no sweep.json); run pmrobot sweep first")
    manifest = json.loads(manifest_path.read_text())
    families: dict[str, list[dict]] = {}
    missing = []
    for cell in manifest["cells"]:
        run = sweep_dir / "cells" / cell["name"]
        if (run / "evaluation.json").exists() and (run / "evals.csv").exists():
            families.setdefault(cell["family"], []).append({**cell, "run": run})
        else:
            missing.append(cell["name"])
    if not families:
        raise ReportError(f"{sweep_dir}: no cell is complete yet")
    lines = [f"# Sweep {manifest['name']}", ""]
    if missing:
        lines += [f"Not complete, left out: {', '.join(missing)}.", ""]
    for family, cells in families.items():
        arm_of = {str(c["run"]): c["arm"] for c in cells}
        groups = compare_runs([c["run"] for c in cells], group_of=lambda r, arm_of=arm_of: arm_of[r["run"]])
        lines += [f"## {family}", "", "### Ablation: trials to threshold and final greedy returns", ""]
        lines += ablation_table(groups)
        lines += ["", f"![learning curves](curves-{family}.png)", "", f"![trials to threshold](thresholds-{family}.png)", ""]
        lines += [format_comparison(groups), ""]
        plot_group_curves(mean_curves(groups, "ci95"), sweep_dir / f"curves-{family}.png", band="mean, 95 % CI over seeds")
        plot_thresholds([(arm, o, [r["trials_to_threshold"][o] for r in rs]) for arm, rs in groups.items() for o in OBJECTIVES], sweep_dir / f"thresholds-{family}.png")
    lines += [
        "Final return: each seed's mean greedy own-objective return over the evaluations of its last 200 trials; "
        "mean ± half-width of the 95 % confidence interval (Student's t) across seeds.",
    ]
    out = sweep_dir / "report.md"
    atomic_write_text(out, "\n".join(lines) + "\n")
    return out
