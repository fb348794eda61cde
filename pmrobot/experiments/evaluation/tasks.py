"""`pmrobot evaluate` on a run trained across tasks: the held-out (start, target) pairs, each against
the policies that need no learning on that same pair, then the rates and margins over all pairs.

Per pair: every behaviour greedily, the controller alone, and the best constant torque pair per
behaviour (`pmrobot.experiments.evaluation.baselines`), all from the pair's start to its target; the paper's
claims (`evaluation.orderings`) and what learning adds (`claims.learning_claims`, `learning_margins`).
Over the pairs: how often all three arrive, the claims hold and each behaviour beats its constant by
the margins, and each margin's distribution (mean with its 95 % CI, median, extremes, losses).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.env.settings import field_resolution
from pmrobot.env.tasks import task_set
from pmrobot.experiments.evaluation.baselines import best_constants
from pmrobot.experiments.evaluation.claims import PREFIX, RULE, bar_halves, learning_claims, learning_margins, room_closed
from pmrobot.experiments.evaluation.stats import ci95
from pmrobot.experiments.optimum.gaps import gaps, summary
from pmrobot.learn.rollouts import evaluate_greedy

MARGIN_KEYS = ("energy_over_constant_pct", "hasty_over_constant_pct", "safe_over_constant_m", "safe_danger_time_saved_s")
DEFAULT_TASKS = 20
"""held-out pairs `evaluate` runs on a run trained across tasks"""
MAX_TASKS = 1000
"""held-out pairs at most: each costs about 30 episodes"""


def task_world(world, task):
    """`world` with the task's start pose and target: the world its reference optimum is solved for."""
    return dataclasses.replace(world, start_position=task.start, start_heading_deg=task.heading_deg, target_position=task.target)


def evaluate_tasks(env, learner, cfg, count: int = DEFAULT_TASKS, seed: int = 0, record: bool = False, metrics=None, orderings=None,
                   with_optimum: bool = False, progress=None) -> tuple[dict, list]:
    """({"count", "seed", "pairs": [...], "summary": {...}}, the recorded episodes per pair if `record`).
    `metrics(episode) -> dict` and `orderings(behaviours) -> dict` are the evaluation's own.
    `with_optimum`: also solve each pair's reference optimum (`pmrobot.experiments.optimum.solve`, the
    optimum extra; a minute or more a pair), judge the claims' exceptions against it and report each
    behaviour's gap to it. `progress(k, count)` after each pair."""
    tasks = task_set(env.base_world, field_resolution(cfg.env, env.base_world)).held_out_tasks(count, seed)
    pairs, recorded = [], []
    for k, task in enumerate(tasks):
        options = task.options()
        episodes = evaluate_greedy(env, learner, record=record, options=options)
        behaviours = {ep.behaviour: metrics(ep) for ep in episodes}
        behaviours.update({PREFIX + b: m for b, m in best_constants(env, cfg.env.qnet_torque_bound, cfg.learner.grid_size, metrics, options).items()})
        best = None
        if with_optimum:
            from pmrobot.experiments.optimum.solve import optimum

            best = summary(optimum(task_world(env.base_world, task), cfg.env))
        claims = {**orderings(behaviours), **learning_claims(behaviours, best)}
        margins = learning_margins(behaviours)
        margins["hasty_over_constant_pct"] = 100 * margins["hasty_over_constant_s"] / behaviours[PREFIX + "hasty"]["time_s"]
        pairs.append({
            "start_area": task.start_area, "start": list(task.start), "heading_deg": task.heading_deg, "target": list(task.target),
            "target_origin": task.target_origin,
            "rows": {name: {k: m[k] for k in ("reached", "time_s", "energy", "danger_time_s", "min_danger_distance_m", "collisions", *(("u_q",) if "u_q" in m else ()))}
                     for name, m in behaviours.items()},
            "claims": claims,
            "margins": {key: round(margins[key], 6) for key in MARGIN_KEYS},
        })
        if best is not None:
            pairs[-1]["optimum"] = best
            pairs[-1]["optimum_gaps"] = {b: g for b, g in gaps(behaviours, best).items() if b in OBJECTIVES or b.startswith(PREFIX)}
            pairs[-1]["bar_halves"] = bar_halves(claims)
            pairs[-1]["room_closed"] = room_closed(behaviours, best)
        if record:
            recorded.append(episodes[: len(OBJECTIVES)])
        if progress is not None:
            progress(k + 1, len(tasks))
    return {"count": count, "seed": seed, "pairs": pairs, "summary": summarise(pairs)}, recorded


def _distribution(values: list[float]) -> dict:
    a = np.asarray([v for v in values if v is not None and not math.isnan(v)], dtype=float)
    if not len(a):
        return {"n": 0}
    return {"n": int(len(a)), "mean": round(float(a.mean()), 4), "ci95": round(float(ci95(a)), 4), "median": round(float(np.median(a)), 4),
            "min": round(float(a.min()), 4), "max": round(float(a.max()), 4), "losses": int((a < 0).sum())}


CONTROLLER_KEYS = {"energy_over_controller_pct": "energy", "hasty_over_controller_pct": "hasty", "safe_over_controller_m": "safe",
                   "safe_danger_time_saved_over_controller_s": "safe"}
"""each behaviour against the controller alone on the same pair (u_q = 0), and the behaviour it is read from"""


def over_controller(pair: dict) -> dict[str, float]:
    """What each behaviour of a pair adds over the controller alone on it, positive where it helps:
    energy and time saved [%], extra minimum distance from danger [m], danger time saved [s]."""
    rows, alone = pair["rows"], pair["rows"]["potential_field"]
    return {
        "energy_over_controller_pct": 100 * (alone["energy"] - rows["energy"]["energy"]) / alone["energy"],
        "hasty_over_controller_pct": 100 * (alone["time_s"] - rows["hasty"]["time_s"]) / alone["time_s"],
        "safe_over_controller_m": rows["safe"]["min_danger_distance_m"] - alone["min_danger_distance_m"],
        "safe_danger_time_saved_over_controller_s": alone["danger_time_s"] - rows["safe"]["danger_time_s"],
    }


def summarise(pairs: list[dict]) -> dict:
    """Rates over the pairs and the distribution of every margin (over the pairs where the behaviour arrives)."""
    n = len(pairs)

    def rate(test) -> dict:
        held = sum(bool(test(p)) for p in pairs)
        return {"held": held, "of": n, "rate": round(held / n, 4) if n else 0.0}

    out = {
        "all_arrive": rate(lambda p: p["claims"]["all_reach"]),
        "paper_claims": rate(lambda p: all(v for k, v in p["claims"].items() if k in PAPER_CLAIM_KEYS)),
    }
    for b in OBJECTIVES:
        out[f"{b}_beats_best_constant_at_all"] = rate(lambda p, b=b: p["claims"][f"{b}_beats_best_constant_at_all"])
        out[f"{b}_beats_best_constant_by_margin"] = rate(lambda p, b=b: p["claims"][f"{b}_beats_best_constant_by_margin"])
        if pairs and all(f"{b}_{RULE}" in p["claims"] for p in pairs):  # pairs evaluated since the bar's rule had its flag
            out[f"{b}_within_margin_of_optimum"] = rate(lambda p, b=b: p["claims"].get(f"{b}_within_margin_of_optimum", False))
            out[f"{b}_{RULE}"] = rate(lambda p, b=b: p["claims"][f"{b}_{RULE}"])
    arrives = {"energy_over_constant_pct": "energy", "hasty_over_constant_pct": "hasty", "safe_over_constant_m": "safe", "safe_danger_time_saved_s": "safe"}
    out["margins"] = {k: _distribution([p["margins"][k] for p in pairs if p["rows"][b]["reached"]]) for k, b in arrives.items()}
    out["over_controller"] = {k: _distribution([over_controller(p)[k] for p in pairs if p["rows"][b]["reached"]]) for k, b in CONTROLLER_KEYS.items()}
    if pairs and all("optimum_gaps" in p for p in pairs):
        own = {"energy": "energy_pct", "hasty": "time_pct", "safe": "safe_distance_m"}
        out["optimum_gaps"] = {b: _distribution([p["optimum_gaps"].get(b, {}).get(key) for p in pairs]) for b, key in own.items()}
    return out


PAPER_CLAIM_KEYS = (
    "energy_least_energy", "hasty_fastest", "safe_least_danger", "safe_slower_than_hasty",
    "energy_beats_controller", "hasty_beats_controller", "safe_beats_controller", "safe_beats_its_controller",
)
"""the paper's eight claims (`evaluation.orderings` but `all_reach`)"""


def format_tasks(result: dict) -> list[str]:
    """The held-out tasks' read-out: rates, then each margin's distribution (derived from the pairs, so
    that a file written before a read-out was added shows it too)."""
    return format_summary(summarise(result["pairs"]), f"held-out tasks: {result['count']} (start, target) pairs never trained on (draw "
                          f"seed {result['seed']}); per pair against the best constant u_q on that pair")


def format_summary(s: dict, head: str, unit: str = "pairs") -> list[str]:
    """`summarise`'s rates and margin distributions as lines under `head`; `unit`: what was summarised
    over ('pairs', 'worlds')."""

    def said(key: str) -> str:
        r = s[key]
        return f"{r['held']}/{r['of']} ({100 * r['rate']:.0f} %)"

    lines = [
        head,
        f"  all three arrive {said('all_arrive')}; the paper's eight claims hold {said('paper_claims')}",
        "  beat their best constant by the margins (at all): " + ", ".join(
            f"{b} {said(f'{b}_beats_best_constant_by_margin')} ({s[f'{b}_beats_best_constant_at_all']['held']})" for b in OBJECTIVES),
        *([f"  the bar (beats its constant by the margin, or within the margin of the {unit[:-1]}'s optimum): " + ", ".join(
            f"{b} {said(f'{b}_{RULE}')} ({s[f'{b}_within_margin_of_optimum']['held']} near the optimum)" for b in OBJECTIVES)] if f"energy_{RULE}" in s else []),
        f"  margins over the best constant, over the {unit} where the behaviour arrives (mean ± 95 % CI; median; min..max; losses):",
    ]
    names = {"energy_over_constant_pct": ("energy saved", "%"), "hasty_over_constant_pct": ("hasty time saved", "%"),
             "safe_over_constant_m": ("safe farther from danger", "m"), "safe_danger_time_saved_s": ("safe less time in danger", "s")}
    for key, (name, what) in names.items():
        d = s["margins"][key]
        if not d["n"]:
            lines.append(f"    {name}: none")
            continue
        lines.append(f"    {name} [{what}]: {d['mean']:+.2f} ± {d['ci95']:.2f}; {d['median']:+.2f}; {d['min']:+.2f}..{d['max']:+.2f}; "
                     f"{d['losses']} of {d['n']} below 0")
    lines.append(f"  margins over the controller alone (u_q = 0) on the same {unit} (mean ± 95 % CI; min..max; losses):")
    names = {"energy_over_controller_pct": ("energy saved", "%"), "hasty_over_controller_pct": ("hasty time saved", "%"),
             "safe_over_controller_m": ("safe farther from danger", "m"), "safe_danger_time_saved_over_controller_s": ("safe less time in danger", "s")}
    for key, (name, what) in names.items():
        d = s["over_controller"][key]
        lines.append(f"    {name} [{what}]: " + (f"{d['mean']:+.2f} ± {d['ci95']:.2f}; {d['min']:+.2f}..{d['max']:+.2f}; {d['losses']} of {d['n']} below 0"
                                              if d["n"] else "none"))
    if "optimum_gaps" in s:
        lines.append(f"  gaps to each {unit[:-1]}'s reference optimum (energy above the least [%], time above the least [%], nearer danger [m]; mean ± 95 % CI; min..max):")
        for b, d in s["optimum_gaps"].items():
            lines.append(f"    {b}: " + (f"{d['mean']:+.2f} ± {d['ci95']:.2f}; {d['min']:+.2f}..{d['max']:+.2f} (n={d['n']})" if d["n"] else "none arrives"))
    return lines


def plot_task_routes(world, pairs: list[dict], recorded: list, path) -> None:
    """The held-out routes: one panel per behaviour, every pair's greedy route from its start (dot) to its target."""
    from pmrobot.env.drawing import BEHAVIOUR_COLOURS, draw_world, save_figure, subplots

    fig, axes = subplots(1, len(OBJECTIVES), figsize=(4.4 * len(OBJECTIVES), 4.6), squeeze=False)
    for b, (ax, name) in enumerate(zip(axes[0], OBJECTIVES)):
        draw_world(ax, world)
        arrived = 0
        for pair, episodes in zip(pairs, recorded):
            ep = episodes[b]
            tr = ep.trajectory
            ax.plot(tr["x"], tr["y"], color=BEHAVIOUR_COLOURS.get(name, "tab:purple"), linewidth=1.0, alpha=0.7, linestyle="-" if ep.reached else ":")
            ax.plot(*pair["start"], "o", color="black", markersize=2.5)
            arrived += ep.reached
        ax.set_title(f"{name}: {len(pairs)} held-out pairs, {arrived} arrive (dotted: not)", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
