"""`pmrobot evaluate RUN --worlds DIR|FILES...`: a trained run on a set of worlds, one row per world,
each against the policies that need no learning on that world, then the rates and margins over the
worlds it never trained on.

Per world, from its own start to its own target: every behaviour greedily, the controller alone, and
each behaviour's best constant torque pair on that world (`pmrobot.experiments.evaluation.baselines`);
the paper's claims and the bar's rule (`claims.learning_claims`), judged against the world's reference
optimum where one is shipped (`optimum.gaps.optimum_for`), with the share of the room closed. The
world's fields come from its own file; the learner's inputs must be normalised as they were in
training (`env.input_distance_m` > 0 and `env.position_inputs: false` make them the same on every
map), or the world is refused. The summary is `tasks.summarise`'s, over the worlds the run did not
train on (those it did are listed and marked, and summarised apart).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.env.world_env import WorldEnv
from pmrobot.experiments.evaluation.baselines import best_constants
from pmrobot.experiments.evaluation.claims import PREFIX, RULE, bar_halves, learning_claims, learning_margins, room_closed
from pmrobot.experiments.evaluation.run import episode_metrics, orderings
from pmrobot.experiments.evaluation.tasks import MARGIN_KEYS, format_summary, summarise
from pmrobot.experiments.optimum.gaps import gaps, optimum_for, summary
from pmrobot.files.atomic import atomic_write_text
from pmrobot.learn.build import load_learner
from pmrobot.learn.rollouts import evaluate_greedy
from pmrobot.learn.runfolder import RunFileError, run_worlds
from pmrobot.world.worldfile import load_world
from pmrobot.world.worldset import world_set_paths

ROW_KEYS = ("reached", "time_s", "energy", "danger_time_s", "min_danger_distance_m", "collisions")


def worlds_label(specs: list[str | Path]) -> str:
    """The name the read-out of a set is filed under: a single folder's or set file's name, else 'worlds'."""
    if len(specs) == 1:
        path = Path(specs[0])
        if path.is_dir() or path.suffix in (".yaml", ".yml"):
            return path.stem if path.suffix else path.name
    return "worlds"


def evaluate_worlds(run_dir: str | Path, specs: list[str | Path], figures: bool = True, progress=None, label: str | None = None) -> dict:
    """The run on every world `specs` names (`world_set_paths`); writes evaluation-worlds-<label>.json
    (and with `figures` the small multiples worlds-<label>.png) into the run folder (`label`: default
    `worlds_label(specs)`). `progress(k, n)` after each world."""
    run_dir = Path(run_dir)
    paths = world_set_paths(specs)
    worlds = [load_world(p) for p in paths]  # every file checked before any rollout
    cfg, trained, learner = load_learner(run_dir)
    seen = {dataclasses.replace(w, source="") for w in run_worlds(run_dir)}
    env_cfg = dataclasses.replace(cfg.env, tasks=False)
    entries, recorded = [], []
    for k, (path, world) in enumerate(zip(paths, worlds)):
        env = WorldEnv(world, env_cfg)
        if env.input_offset.shape != learner.input_offset.shape or not (
            np.array_equal(env.input_offset, learner.input_offset) and np.array_equal(env.input_scale, learner.input_scale)
        ):
            raise RunFileError(
                f"{path}: the run {run_dir} scales its inputs to the world it trained on, so they would mean something else on "
                f"'{world.name}': train with env.input_distance_m > 0 and env.position_inputs: false (train/general.yaml)"
            )
        episodes = evaluate_greedy(env, learner, record=figures)
        behaviours = {ep.behaviour: episode_metrics(ep) for ep in episodes}
        behaviours.update({PREFIX + b: m for b, m in best_constants(env, cfg.env.qnet_torque_bound, cfg.learner.grid_size, episode_metrics).items()})
        reference = optimum_for(world, cfg.env)
        best = summary(reference) if reference is not None else None
        claims = {**orderings(behaviours), **learning_claims(behaviours, best)}
        margins = learning_margins(behaviours)
        margins["hasty_over_constant_pct"] = 100 * margins["hasty_over_constant_s"] / behaviours[PREFIX + "hasty"]["time_s"]
        entry = {
            "world": world.name, "source": str(path), "trained_on": dataclasses.replace(world, source="") in seen,
            "rows": {name: {key: m[key] for key in (*ROW_KEYS, *(("u_q",) if "u_q" in m else ()))} for name, m in behaviours.items()},
            "claims": claims, "bar_halves": bar_halves(claims), "room_closed": room_closed(behaviours, best),
            "margins": {key: round(margins[key], 6) for key in MARGIN_KEYS},
        }
        if best is not None:
            entry["optimum"] = {"source": reference["source"], **best}
            entry["optimum_gaps"] = {b: g for b, g in gaps(behaviours, best).items() if b in OBJECTIVES or b.startswith(PREFIX)}
        entries.append(entry)
        if figures:
            recorded.append((world, episodes[: len(OBJECTIVES) + 1]))
        if progress is not None:
            progress(k + 1, len(paths))
    unseen = [e for e in entries if not e["trained_on"]]
    label = label or worlds_label(specs)
    result = {
        "run": str(run_dir), "recipe": cfg.recipe, "seed": cfg.seed, "trials": cfg.trials, "trained_on_worlds": len(seen),
        "label": label, "worlds": entries,
        "summary": summarise(unseen) if unseen else None,
        "summary_trained_on": summarise([e for e in entries if e["trained_on"]]) if len(unseen) < len(entries) else None,
    }
    atomic_write_text(run_dir / f"evaluation-worlds-{label}.json", json.dumps(result, indent=2) + "\n")
    if figures:
        plot_world_routes(recorded, entries, run_dir / f"worlds-{label}.png")
    return result


def _fmt(x, digits: int = 1) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:+.{digits}f}"


def format_worlds(result: dict) -> str:
    """One row per world (the behaviours' margins over their best constants, whether each counts by the
    bar's rule and by which half, arrival, the claims), then the summary over the unseen worlds."""
    from pmrobot.experiments.evaluation.tasks import PAPER_CLAIM_KEYS

    half = {"by margin": "m", "near the optimum": "o", "both": "m", "neither": "-"}
    lines = [
        f"{result['run']} (trained on {result['trained_on_worlds']} world{'s' if result['trained_on_worlds'] != 1 else ''}) on "
        f"{len(result['worlds'])} worlds ({result['label']}); per world against its own best constants and controller alone",
        "  counts: m = beats its best constant by the margin, o = within the margin of the world's optimum, - = neither",
        f"  {'world':<24} arrive claims  energy %  hasty %  safe m  counts(e h s)  room closed (e h s)",
    ]
    for e in result["worlds"]:
        c, m = e["claims"], e["margins"]
        arrive = sum(e["rows"][b]["reached"] for b in OBJECTIVES)
        claims = sum(bool(c.get(k)) for k in PAPER_CLAIM_KEYS)
        counts = " ".join(half.get(e["bar_halves"].get(b, "neither"), "-") for b in OBJECTIVES)
        room = " ".join(_fmt(e["room_closed"].get(b), 2) for b in OBJECTIVES)
        name = e["world"] + (" *" if e["trained_on"] else "")
        lines.append(f"  {name:<24} {arrive}/3    {claims}/8  {_fmt(m['energy_over_constant_pct']):>8} {_fmt(m['hasty_over_constant_pct']):>8} "
                     f"{_fmt(m['safe_over_constant_m'], 2):>7}  {counts:<13}  {room}")
    if any(e["trained_on"] for e in result["worlds"]):
        lines.append("  * trained on: not in the summary below")
    if result["summary"] is not None:
        lines += format_summary(result["summary"], f"unseen worlds: {sum(not e['trained_on'] for e in result['worlds'])}, each against its own "
                                "best constant u_q", unit="worlds")
    return "\n".join(lines)


def plot_world_routes(recorded: list, entries: list[dict], path) -> None:
    """Small multiples: every world with its three greedy routes and the controller alone's (dotted: did not arrive)."""
    from pmrobot.env.drawing import BEHAVIOUR_COLOURS, draw_world, save_figure, subplots

    n = len(recorded)
    cols = min(n, 6)
    rows = -(-n // cols)
    fig, axes = subplots(rows, cols, figsize=(2.6 * cols, 2.4 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax, (world, episodes), entry in zip(axes.flat, recorded, entries):
        draw_world(ax, world, labels=False)
        for ep in episodes:
            tr = ep.trajectory
            ax.plot(tr["x"], tr["y"], color=BEHAVIOUR_COLOURS.get(ep.behaviour, "tab:purple"), linewidth=1.0,
                    linestyle="-" if ep.reached else ":", alpha=0.9 if ep.behaviour in OBJECTIVES else 0.6)
        counted = "".join(b[0].upper() if entry["claims"].get(f"{b}_{RULE}") else "." for b in OBJECTIVES)
        ax.set_title(f"{world.name}{' (trained)' if entry['trained_on'] else ''}  {counted}", fontsize=7)
        ax.set_xlabel("")
        ax.set_ylabel("")
        ax.tick_params(labelsize=5)
    fig.suptitle("green energy, red hasty, blue safe, grey the controller alone (dotted: did not arrive); letters: the behaviours that "
                 "count by the bar's rule", fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.35 / (2.4 * rows)))
    save_figure(fig, path)
