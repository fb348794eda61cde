"""`pmrobot report SWEEP_DIR`: a sweep's cells aggregated per arm — learning curves with 95 %
confidence bands across seeds, the paper's orderings per seed, and the ablation table (trials to
threshold, final returns) — as PNGs and one Markdown file, written into the sweep folder."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.campaigns.runstats import compare_runs, format_comparison, held_count, mean_curves, median_trials
from pmrobot.experiments.evaluation.claims import PREFIX, learning_margins
from pmrobot.experiments.evaluation.stats import ci95
from pmrobot.experiments.optimum.gaps import beaten, gaps, optimum_of_run
from pmrobot.files.atomic import atomic_write_text


class ReportError(Exception):
    pass


def ablation_table(groups: dict[str, list[dict]]) -> list[str]:
    """Per arm and objective: trials to threshold (median over seeds, never counting as latest; how many
    seeds reach it, and their mean ± 95 % CI) and the final greedy return (mean ± 95 % CI of each
    seed's mean over the last 200 trials)."""
    head = "| arm | seeds | " + " | ".join(f"{o}: trials to threshold | {o}: final return" for o in OBJECTIVES) + " |"
    lines = [head, "|" + "---|" * (2 + 2 * len(OBJECTIVES))]
    for arm, results in groups.items():
        cells = [arm, str(len(results))]
        for o in OBJECTIVES:
            values = [r["trials_to_threshold"][o] for r in results]
            reached = [v for v in values if v is not None]
            spread = f"; {np.mean(reached):.0f} ± {float(ci95(np.array(reached, dtype=float))):.0f}" if reached else ""
            cells.append(f"{median_trials(values)} ({len(reached)}/{len(values)} reach it{spread})")
            f = np.array([r["final_levels"][o] for r in results if r["final_levels"][o] is not None])
            cells.append(f"{f.mean():.1f} ± {float(ci95(f)):.1f}" if len(f) else "n/a")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def margins(behaviours: dict[str, dict]) -> dict[str, float]:
    """How far each ordering claim holds (positive) or fails (negative) in one evaluation: energy's
    saving over the next-best behaviour [%], hasty's lead over the next-fastest [s], safe's extra
    distance from danger over the nearer of the other two [m]; and what each behaviour adds over its
best constant torque pair (`pmrobot.experiments.evaluation.baselines`): energy saved [%], time saved [s], extra
distance from danger [m]."""
    e, h, s = behaviours["energy"], behaviours["hasty"], behaviours["safe"]
    over = learning_margins(behaviours)  # NaN for evaluations made before the baselines existed
    return {
        "energy_saving_pct": 100 * (min(h["energy"], s["energy"]) - e["energy"]) / min(h["energy"], s["energy"]),
        "hasty_lead_s": min(e["time_s"], s["time_s"]) - h["time_s"],
        "safe_extra_distance_m": s["min_danger_distance_m"] - max(e["min_danger_distance_m"], h["min_danger_distance_m"]),
        "energy_over_constant_pct": over["energy_over_constant_pct"],
        "hasty_over_constant_s": over["hasty_over_constant_s"],
        "safe_over_constant_m": over["safe_over_constant_m"],
    }


def claims_table(families: dict[str, list[dict]]) -> list[str]:
    """One row per arm (world, config and overrides): each claim held in k of n seeds, and the margins
    (mean ± 95 % CI across seeds, see `margins`), and the contacts of the learned behaviours over its seeds."""
    arms: dict[str, list[dict]] = {}
    for cells in families.values():
        for cell in cells:
            arms.setdefault(cell["arm"], []).append(cell)
    loaded = {arm: [json.loads((c["run"] / "evaluation.json").read_text()) for c in cells] for arm, cells in arms.items()}
    claims = list(dict.fromkeys(c for results in loaded.values() for r in results for c in r["orderings"]))
    rows, exceptions = [], []
    for arm, results in loaded.items():
        cells_out = [arm, str(len(results)), *(held_count(results, c) for c in claims), bar_count(results)]
        for values in zip(*(margins(r["behaviours"]).values() for r in results)):
            cells_out.append(_mean_ci(list(values)))
        cells_out.append(str(sum(r["behaviours"][b]["collisions"] for r in results for b in OBJECTIVES)))
        rows.append("| " + " | ".join(cells_out) + " |")
        named = sorted({b for r in results for b in r.get("bar_exceptions", [])})
        if named:
            exceptions.append(f"{arm}: {', '.join(named)}")
    head = ["world-config[-overrides]", "seeds", *(c.replace("_", " ") for c in claims), "every claim by margin", "energy saving [%]", "hasty lead [s]",
            "safe extra distance [m]", "energy over best constant [%]", "hasty over best constant [s]", "safe over best constant [m]", "collisions"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head), *rows]
    if exceptions:
        out += ["", "Judged against the reference optimum, their best constant being already within the margin of it: " + "; ".join(exceptions) + "."]
    return out


HELD_OUT_HEAD = ["all arrive", "the paper's claims", "energy by margin", "hasty by margin", "safe by margin",
                 "energy over its constant [%] (losing pairs)", "hasty over its constant [%] (losing pairs)",
                 "safe over its constant [m] (losing pairs)", "energy over the controller alone [%]", "hasty over the controller alone [%]",
                 "safe over the controller alone [m / s less in danger]"]
"""the columns of `held_out_cells`"""


def held_out_cells(results: list[dict]) -> list[str]:
    """The held-out pairs of several seeds' evaluations (their "tasks" parts) as table cells (HELD_OUT_HEAD):
    pairs summed over the seeds, margins the mean ± 95 % CI of the per-seed means, with the losing pairs."""
    from pmrobot.experiments.evaluation.tasks import summarise

    summaries = [summarise(r["pairs"]) for r in results]  # derived from the pairs, whatever the file's version
    cells = []
    for rate in ["all_arrive", "paper_claims", *(f"{b}_beats_best_constant_by_margin" for b in OBJECTIVES)]:
        held, of = sum(s[rate]["held"] for s in summaries), sum(s[rate]["of"] for s in summaries)
        cells.append(f"{held}/{of} ({100 * held / of:.0f} %)" if of else "-")
    for part, key in [("margins", "energy_over_constant_pct"), ("margins", "hasty_over_constant_pct"), ("margins", "safe_over_constant_m")]:
        means = [s[part][key].get("mean") for s in summaries]
        losses, pairs = sum(s[part][key].get("losses", 0) for s in summaries), sum(s[part][key].get("n", 0) for s in summaries)
        cells.append(f"{_mean_ci(means)} ({losses} of {pairs})")
    over = [s["over_controller"] for s in summaries]
    cells += [_mean_ci([o[k].get("mean") for o in over]) for k in ("energy_over_controller_pct", "hasty_over_controller_pct")]
    cells.append(_mean_ci([o["safe_over_controller_m"].get("mean") for o in over]) + " / "
                 + _mean_ci([o["safe_danger_time_saved_over_controller_s"].get("mean") for o in over]))
    return cells


def tasks_table(families: dict[str, list[dict]]) -> list[str]:
    """One row per arm whose evaluations ran held-out tasks (`pmrobot.experiments.evaluation.tasks`); [] if none did."""
    arms: dict[str, list[dict]] = {}
    for cells in families.values():
        for cell in cells:
            result = json.loads((cell["run"] / "evaluation.json").read_text())
            if result.get("tasks"):
                arms.setdefault(cell["arm"], []).append(result["tasks"])
    if not arms:
        return []
    head = ["arm", "seeds", *HELD_OUT_HEAD]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    rows += ["| " + " | ".join([arm, str(len(results)), *held_out_cells(results)]) + " |" for arm, results in arms.items()]
    return rows


def bar_count(results: list[dict]) -> str:
    """'k/n': the evaluations where every claim holds, the margins over the best constants included
    (evaluations made before the margin test: 'n/a')."""
    checked = [r for r in results if any(c.endswith("_by_margin") for c in r["orderings"])]
    held = sum(all(v for c, v in r["orderings"].items() if not c.endswith("_at_all")) for r in checked)
    return f"{held}/{len(checked)}" if checked else "n/a"


GAP_COLUMNS = (("energy", "energy_pct", "energy above least [%]"), ("hasty", "time_pct", "time above least [%]"),
               ("safe", "safe_distance_m", "nearer danger than the safe optimum [m]"))


def _mean_ci(values: list[float]) -> str:
    """mean ± 95 % CI of the values given (None and NaN: left out, and then 'n=k' says how many are in)."""
    a = np.asarray([v for v in values if v is not None], dtype=float)
    a = a[~np.isnan(a)]
    n = "" if len(a) == len(values) else f" (n={len(a)})"
    return "-" if not len(a) else (f"{a.mean():+.2f} ± {float(ci95(a)):.2f}" if len(a) > 1 else f"{a.mean():+.2f}") + n


def optimum_table(families: dict[str, list[dict]]) -> list[str]:
    """Per arm: each behaviour's and its best constant's gap to the reference optimum on its own
    objective (mean ± 95 % CI across seeds), and the rows that beat the optimum beyond its tolerance."""
    rows, missing = [], []
    for cells in families.values():
        arms: dict[str, list] = {}
        for cell in cells:
            evaluation = json.loads((cell["run"] / "evaluation.json").read_text())
            optimum = evaluation.get("optimum") or optimum_of_run(cell["run"])
            if optimum is None:
                missing.append(cell["arm"])
                continue
            arms.setdefault(cell["arm"], []).append(gaps(evaluation["behaviours"], optimum))
        for arm, per_seed in arms.items():
            out = [arm, str(len(per_seed))]
            for name, key, _ in GAP_COLUMNS:
                for row in (name, PREFIX + name):
                    out.append(_mean_ci([g[row][key] for g in per_seed if row in g and key in g[row]]))
            out.append(str(sum(len(beaten(g)) for g in per_seed)))
            rows.append("| " + " | ".join(out) + " |")
    head = ["world-config[-overrides]", "seeds"]
    for name, _, title in GAP_COLUMNS:
        head += [f"{name}: {title}", f"best constant: {title}"]
    head.append("beats the optimum")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head), *rows]
    if missing:
        lines += ["", f"No reference optimum for: {', '.join(sorted(set(missing)))} (pmrobot optimum WORLD --config CONFIG -o worlds/optima/WORLD.json)."]
    return lines


def report(sweep_dir: str | Path) -> Path:
    """Write report.md, curves-<family>.png and thresholds-<family>.png into the sweep folder; returns report.md."""
    from pmrobot.experiments.media.plots import plot_group_curves, plot_thresholds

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
    lines += ["## The paper's claims per arm (seeds where each holds) and their margins", ""]
    lines += claims_table(families)
    lines += [
        "",
        "Margins, mean ± 95 % CI across seeds (positive: the claim holds by that much): energy's saving over the "
        "next-best behaviour, hasty's lead over the next-fastest, safe's minimum distance from danger beyond the "
        "nearer of the other two; and each behaviour over its best constant torque pair on the same controller (the best "
        "policy that needs no learning): energy saved, time saved, extra distance from danger ('-' for evaluations made "
        "before the baselines; '(n=k)': over the k seeds where it is defined, e.g. those whose behaviours arrive). "
        "'beats best constant at all': by any margin; 'by margin': energy by 2 %, time by 5 %, safe by 0.5 m of "
        "minimum distance from danger or 0.5 s less in it. 'every claim by margin': the seeds where every claim "
        "holds, the margins over the best constants included. Collisions: contacts begun by the three learned "
        "behaviours over the arm's seeds.",
        "",
        "## Gaps to the reference optimum (pmrobot optimum) per arm",
        "",
        *optimum_table(families),
        "",
        "Each behaviour and its best constant torque pair against the optimum of its own objective, mean ± 95 % CI "
        "across seeds (arriving rollouts only): energy above the least energy, time above the least time, minimum distance "
        "from danger short of the safe optimum's. 'beats the optimum': rows better than an optimum by more than its "
        "tolerance (2 %, 0.05 m), each a bug in one of the two.",
        "",
    ]
    held_out = tasks_table(families)
    if held_out:
        lines += ["## Held-out tasks per arm (runs trained across a world's tasks)", "", *held_out, "",
                  "Each seed evaluated on its held-out (start, target) pairs, each pair against its own best constant torque pair: "
                  "the pairs where all three arrive, the paper's eight claims hold, and each behaviour beats its constant by the "
                  "margins, summed over the seeds; then each margin's per-seed mean (over the pairs where the behaviour arrives), "
                  "mean ± 95 % CI across seeds, and the pairs that lose, summed; then each behaviour's per-seed mean margin over the "
                  "controller alone (u_q = 0) on the same pairs, mean ± 95 % CI across seeds.", ""]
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
