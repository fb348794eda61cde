"""`pmrobot report SWEEP_DIR`: a sweep's cells aggregated per arm — learning curves with 95 %
confidence bands across seeds, the paper's orderings per seed, and the ablation table (trials to
threshold, final returns) — as PNGs and one Markdown file, written into the sweep folder."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.campaigns.runstats import compare_runs, format_comparison, held_count, mean_curves, median_trials
from pmrobot.experiments.evaluation.claims import PREFIX, RULE, learning_margins, room_closed
from pmrobot.experiments.evaluation.stats import ci95
from pmrobot.experiments.optimum.gaps import beaten, gaps, optimum_of_run, stored_optimum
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
            if not any(o in r["behaviours"] for r in results):  # stock learners of other objectives
                cells += ["-", "-"]
                continue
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
    over = learning_margins(behaviours)  # NaN for evaluations made before the baselines existed
    if not all(b in behaviours for b in OBJECTIVES):  # a stock learner's run: one behaviour, no orderings between behaviours
        nan = float("nan")
        return {"energy_saving_pct": nan, "hasty_lead_s": nan, "safe_extra_distance_m": nan, **{k: over[k] for k in
                ("energy_over_constant_pct", "hasty_over_constant_s", "safe_over_constant_m")}}
    e, h, s = behaviours["energy"], behaviours["hasty"], behaviours["safe"]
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
        cells_out.append(str(sum(r["behaviours"][b]["collisions"] for r in results for b in OBJECTIVES if b in r["behaviours"])))
        rows.append("| " + " | ".join(cells_out) + " |")
        named = sorted({b for r in results for b, half in r.get("bar_halves", {}).items() if half in ("near the optimum", "both")}
                       | {b for r in results for b in r.get("bar_exceptions", [])})  # evaluations made before the bar's rule had its flag
        if named:
            exceptions.append(f"{arm}: {', '.join(named)}")
    head = ["world-config[-overrides]", "seeds", *(c.replace("_", " ") for c in claims), "every claim by margin", "energy saving [%]", "hasty lead [s]",
            "safe extra distance [m]", "energy over best constant [%]", "hasty over best constant [s]", "safe over best constant [m]", "collisions"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head), *rows]
    if exceptions:
        out += ["", "Within the margin of the reference optimum in some seed (the bar's second half): " + "; ".join(exceptions) + "."]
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

    def counted(claim: str, orderings: dict) -> bool:  # the paper's claims and the bar's rule (its halves are in it)
        if claim.endswith(("_at_all", "_within_margin_of_optimum")):
            return False
        return not (claim.endswith("_by_margin") and claim.replace("beats_best_constant_by_margin", RULE) in orderings)

    held = sum(all(v for c, v in r["orderings"].items() if counted(c, r["orderings"])) for r in checked)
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


def _room_closed(evaluation: dict) -> dict:
    """An evaluation's share of the room closed per behaviour, recomputed from its metrics and optimum
    (so that evaluations made before the read-out existed read alike)."""
    return room_closed(evaluation["behaviours"], stored_optimum(evaluation))


def room_table(families: dict[str, list[dict]]) -> tuple[list[str], dict[str, dict[str, dict[str, list]]]]:
    """Per arm, each behaviour's share of the room from its best constant to the reference optimum
    closed (mean ± 95 % CI across seeds, n where some leave no room or do not arrive); and the values
    by recipe arm (the arm without its world), world and seed, for `aggregate_lines`."""
    rows = []
    by_recipe: dict[str, dict[str, dict[str, list]]] = {}
    for cells in families.values():
        arms: dict[str, list[dict]] = {}
        for cell in cells:
            evaluation = json.loads((cell["run"] / "evaluation.json").read_text())
            closed = _room_closed(evaluation)
            arms.setdefault(cell["arm"], []).append(closed)
            recipe = cell["arm"][len(evaluation["world"]) + 1:]
            for b in OBJECTIVES:
                if b in evaluation["behaviours"]:  # a stock learner's run learns one
                    by_recipe.setdefault(recipe, {}).setdefault(b, {}).setdefault(evaluation["world"], []).append(closed.get(b))
        for arm, per_seed in arms.items():
            rows.append("| " + " | ".join([arm, str(len(per_seed)), *(_mean_ci([c.get(b) for c in per_seed]) for b in OBJECTIVES)]) + " |")
    head = ["world-config[-overrides]", "seeds", *(f"{b}: share of the room closed" for b in OBJECTIVES)]
    return ["| " + " | ".join(head) + " |", "|" + "---|" * len(head), *rows], by_recipe


def aggregate_lines(by_recipe: dict[str, dict[str, dict[str, list]]], reps: int = 2000) -> list[str]:
    """rliable's aggregates of the share of the room closed (Agarwal et al., NeurIPS 2021): per recipe
    arm and behaviour the interquartile mean over worlds and seeds with a 95 % stratified bootstrap
    interval, and between every two recipe arms the probability of improvement with its interval.
    Worlds where some seed has no value (no room, or not arriving) are left out and named. Needs the
    `stats` extra; without it, one line that says so."""
    import warnings

    try:
        from rliable import library as rly
        from rliable import metrics
    except ImportError:
        return ["(the interquartile means and probabilities of improvement need rliable: pip install 'pmrobot[stats]')"]

    def matrix(worlds: dict[str, list]) -> tuple[np.ndarray | None, list[str]]:
        kept = {w: v for w, v in worlds.items() if v and all(x is not None for x in v)}
        if not kept or len({len(v) for v in kept.values()}) != 1:
            return None, sorted(worlds)
        return np.array([kept[w] for w in sorted(kept)], dtype=float).T, sorted(set(worlds) - set(kept))  # (seeds, worlds)

    # rliable draws its stratified resamples from numpy's global generator (np.random.choice), besides the
    # RandomState it is given: seeded here, and put back as it was, so that a report is the same every time.
    state = np.random.get_state()
    np.random.seed(0)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="random_state is deprecated", category=FutureWarning)  # rliable's call into arch
            return _aggregates(rly, metrics, by_recipe, matrix, reps)
    finally:
        np.random.set_state(state)


def _aggregates(rly, metrics, by_recipe: dict, matrix, reps: int) -> list[str]:
    lines = ["| recipe arm | behaviour | worlds | seeds | IQM of the share of the room closed [95 % CI] | worlds left out |", "|---|---|---|---|---|---|"]
    scores: dict[str, dict[str, np.ndarray]] = {}
    for recipe, per in by_recipe.items():
        for b in OBJECTIVES:
            m, left = matrix(per.get(b, {}))
            if m is None:
                lines.append(f"| {recipe} | {b} | 0 | - | - | {', '.join(left) or '-'} |")
                continue
            scores.setdefault(b, {})[recipe] = m
            point, ci = rly.get_interval_estimates({recipe: m}, lambda x: np.array([metrics.aggregate_iqm(x)]), reps=reps,
                                                   random_state=np.random.RandomState(0))
            lines.append(f"| {recipe} | {b} | {m.shape[1]} | {m.shape[0]} | {float(point[recipe][0]):+.2f} [{float(ci[recipe][0, 0]):+.2f}, "
                         f"{float(ci[recipe][1, 0]):+.2f}] | {', '.join(left) or '-'} |")
    pairs = [(b, x, y) for b, arms in scores.items() for i, x in enumerate(arms) for y in list(arms)[i + 1:] if arms[x].shape == arms[y].shape]
    if pairs:
        lines += ["", "| behaviour | P(first arm > second arm) [95 % CI] |", "|---|---|"]
        for b, x, y in pairs:
            key = f"{x},{y}"
            point, ci = rly.get_interval_estimates({key: (scores[b][x], scores[b][y])}, metrics.probability_of_improvement, reps=reps,
                                                   random_state=np.random.RandomState(0))
            lines.append(f"| {b}: {x} over {y} | {float(np.ravel(point[key])[0]):.2f} [{float(np.ravel(ci[key])[0]):.2f}, {float(np.ravel(ci[key])[1]):.2f}] |")
    return lines


def worlds_table(families: dict[str, list[dict]]) -> list[str]:
    """One row per arm and set of worlds its cells were driven on (`pmrobot evaluate --worlds`,
    evaluation-worlds-<label>.json), over the worlds each cell never trained on; [] if none was."""
    arms: dict[tuple[str, str], list[dict]] = {}
    for cells in families.values():
        for cell in cells:
            for path in sorted(cell["run"].glob("evaluation-worlds-*.json")):
                result = json.loads(path.read_text())
                unseen = [e for e in result["worlds"] if not e["trained_on"]]
                if unseen:
                    arms.setdefault((cell["arm"], result["label"]), []).append({"pairs": unseen})
    if not arms:
        return []
    head = ["arm", "worlds", "seeds", *(h.replace("pairs", "worlds") for h in HELD_OUT_HEAD), *(f"{b} counts (the bar's rule)" for b in OBJECTIVES)]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for (arm, label), results in arms.items():
        entries = [e for r in results for e in r["pairs"]]
        rule = [f"{sum(bool(e['claims'].get(f'{b}_{RULE}')) for e in entries)}/{len(entries)}" for b in OBJECTIVES]
        rows.append("| " + " | ".join([arm, label, str(len(results)), *held_out_cells(results), *rule]) + " |")
    return rows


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
    closed, by_recipe = room_table(families)
    lines += ["## Share of the room closed per arm", "", *closed, "",
              "Each behaviour's share of the gap from its best constant torque pair to the reference optimum that it closed on its own "
              "objective: 0 is the constant, 1 the optimum, below 0 worse than the constant (safe: by the minimum distance from danger, or "
              "by the time in danger where the optimum's distance is 0). Mean ± 95 % CI across seeds; '(n=k)': the seeds where the "
              "constant leaves room and both arrive. Aggregated over worlds and seeds (interquartile mean, stratified bootstrap; "
              "probability of improvement between arms of the same worlds and seeds):", "", *aggregate_lines(by_recipe), ""]
    held_out = tasks_table(families)
    if held_out:
        lines += ["## Held-out tasks per arm (runs trained across a world's tasks)", "", *held_out, "",
                  "Each seed evaluated on its held-out (start, target) pairs, each pair against its own best constant torque pair: "
                  "the pairs where all three arrive, the paper's eight claims hold, and each behaviour beats its constant by the "
                  "margins, summed over the seeds; then each margin's per-seed mean (over the pairs where the behaviour arrives), "
                  "mean ± 95 % CI across seeds, and the pairs that lose, summed; then each behaviour's per-seed mean margin over the "
                  "controller alone (u_q = 0) on the same pairs, mean ± 95 % CI across seeds.", ""]
    unseen = worlds_table(families)
    if unseen:
        lines += ["## Worlds never trained on, per arm (evaluate --worlds)", "", *unseen, "",
                  "Each seed's run driven on every world of the set from its own start to its own target, each world against its own "
                  "best constant torque pairs and the controller alone, over the worlds the run never trained on: counted and summed "
                  "over the seeds as the held-out tasks are (the bar's rule in the claims of each world's read-out).", ""]
    for family, cells in families.items():
        arm_of = {str(c["run"]): c["arm"] for c in cells}
        groups = compare_runs([c["run"] for c in cells], group_of=lambda r, arm_of=arm_of: arm_of[r["run"]])
        lines += [f"## {family}", "", "### Ablation: trials to threshold and final greedy returns", ""]
        lines += ablation_table(groups)
        lines += ["", f"![learning curves](curves-{family}.png)", "", f"![trials to threshold](thresholds-{family}.png)", ""]
        lines += [format_comparison(groups), ""]
        plot_group_curves(mean_curves(groups, "ci95"), sweep_dir / f"curves-{family}.png", band="mean, 95 % CI over seeds")
        plot_thresholds([(arm, o, [r["trials_to_threshold"][o] for r in rs]) for arm, rs in groups.items() for o in OBJECTIVES
                         if any(o in r["behaviours"] for r in rs)], sweep_dir / f"thresholds-{family}.png")
    lines += [
        "Final return: each seed's mean greedy own-objective return over the evaluations of its last 200 trials; "
        "mean ± half-width of the 95 % confidence interval (Student's t) across seeds.",
    ]
    out = sweep_dir / "report.md"
    atomic_write_text(out, "\n".join(lines) + "\n")
    return out
