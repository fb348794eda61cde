"""The best constant torque pairs' spread over the fields' node spacing: for each shipped world and
recipe, `env.field_resolution_m` at 0.04, 0.05, 0.06 and 0.07 m, each behaviour's best constant Q-net
torque pair on its controller (what `pmrobot evaluate` stands every learned behaviour beside) and its
figure on its own objective: energy, time [s], least distance from danger [m] (and time in danger).
The navigation controller steers down the distance field, so its spacing moves the route, and the
safe constant's route sits on a knife edge. Writes constant-spread.md and constant-spread.png.

    python train/studies/peers/constant_spread.py -o train/results/peers
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.env.world_env import WorldEnv
from pmrobot.experiments.evaluation.baselines import best_constants
from pmrobot.experiments.evaluation.readout import episode_metrics
from pmrobot.files.atomic import atomic_write_text
from pmrobot.learn.config import load_config
from pmrobot.world.worldfile import load_world

ROOT = Path(__file__).resolve().parents[3]
SPACINGS = (0.04, 0.05, 0.06, 0.07)
RECIPES = ("learned", "general")
WORLDS = ("paper", "concave", "crossing", "gap", "large", "many", "narrow", "overlap", "trap")


def figure(objective: str, m: dict) -> str:
    if not m["reached"]:
        return "does not arrive"
    contact = f", {m['collisions']} contact{'s' if m['collisions'] != 1 else ''}" if m["collisions"] else ""
    if objective == "energy":
        return f"{m['energy']:.4f}{contact}"
    if objective == "hasty":
        return f"{m['time_s']:.1f} s{contact}"
    return f"{m['min_danger_distance_m']:.2f} m" + (f" ({m['danger_time_s']:.1f} s in)" if m["danger_time_s"] else "") + contact


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--out", type=Path, required=True)
    parser.add_argument("--worlds", nargs="+", default=list(WORLDS))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rows, safe = [], {}
    for world_name in args.worlds:
        world = load_world(ROOT / "worlds" / f"{world_name}.yaml")
        for recipe in RECIPES:
            cfg = load_config(ROOT / "train" / f"{recipe}.yaml")
            cells = []
            for spacing in SPACINGS:
                env = WorldEnv(world, dataclasses.replace(cfg.env, field_resolution_m=spacing, tasks=False))
                best = best_constants(env, cfg.env.qnet_torque_bound, cfg.learner.grid_size, episode_metrics)
                cells.append(best)
                safe.setdefault((world_name, recipe), []).append(best["safe"]["min_danger_distance_m"] if best["safe"]["reached"] else float("nan"))
            shipped = cfg.env.field_resolution_m
            for objective in OBJECTIVES:
                shown = [figure(objective, c[objective]) + (" *" if abs(s - shipped) < 1e-9 else "") for s, c in zip(SPACINGS, cells)]
                rows.append(f"| {world_name} | {recipe} | {objective} | " + " | ".join(shown) + " |")
            print(world_name, recipe, "safe:", [round(x, 2) for x in safe[(world_name, recipe)]], flush=True)
    head = ["| world | recipe | behaviour | " + " | ".join(f"{s:g} m" for s in SPACINGS) + " |", "|" + "---|" * (3 + len(SPACINGS))]
    text = ["# The best constants over the fields' node spacing", "",
            "Made by `python train/studies/peers/constant_spread.py -o " + str(args.out) + "`. Each behaviour's best constant Q-net torque "
            "pair of the 5 x 5 grid on its controller (energy: the least energy; hasty: the least time; safe: the least time in danger, "
            "then the farthest from it; among the rollouts that arrive, contact-free first), with `env.field_resolution_m` set to each "
            "spacing and everything else as the recipe ships; * marks the recipe's own spacing (learned 0.05 m, general 0.06 m). "
            "Deterministic: no seed enters.", "", *head, *rows, ""]
    atomic_write_text(args.out / "constant-spread.md", "\n".join(text) + "\n")
    from pmrobot.env.drawing import save_figure, subplots

    fig, axes = subplots(1, 1, figsize=(7, 4), squeeze=False)
    ax = axes[0][0]
    for i, ((world_name, recipe), values) in enumerate(safe.items()):
        ax.plot(SPACINGS, values, "o-" if recipe == "learned" else "s--", color=f"C{i // 2}", label=f"{world_name}, {recipe}")
    ax.set_xlabel("fields' node spacing [m]")
    ax.set_ylabel("best safe constant's least distance from danger [m]")
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    save_figure(fig, args.out / "constant-spread.png")
    print(args.out / "constant-spread.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
