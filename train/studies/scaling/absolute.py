"""Each sweep folder's last snapshots in absolute figures, per world and behaviour (energy; time [s];
least distance from danger [m]), mean ± 95 % CI over the seeds that arrive (n), beside the controller
alone, the best constant (the same in every cell of a world) and Stable-Baselines3's PPO on that
objective's reward alone from the peer sweep folders given with --peers (their own seeds), with
ours minus each. Trains nothing:

    python train/studies/scaling/absolute.py runs/scaling-heads-design-base runs/scaling-drawn-design \\
        --peers runs/peers-paper runs/peers-worlds
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from pmrobot.experiments.evaluation.stats import ci95

MEASURE = {"energy": ("energy", "{:.4f}"), "hasty": ("time_s", "{:.2f} s"), "safe": ("min_danger_distance_m", "{:.2f} m")}


def interval(values: list[float], fmt: str) -> str:
    if not values:
        return "-"
    spread = f" ± {fmt.format(float(ci95(np.array(values)))).split()[0]}" if len(values) > 1 else ""
    return f"{fmt.format(np.mean(values))}{spread} (n={len(values)})"


def evaluations(folder: Path) -> list[dict]:
    return [json.loads(p.read_text()) for p in sorted(folder.glob("cells/*/evaluation.json"))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweeps", nargs="+", type=Path)
    parser.add_argument("--peers", nargs="*", type=Path, default=[])
    args = parser.parse_args()
    ppo: dict[tuple[str, str], list[float]] = {}
    for folder in args.peers:
        for e in evaluations(folder):
            peer = e.get("peer") or {}
            if peer.get("algo") == "ppo" and e["behaviours"][peer["objective"]]["reached"]:
                key, _ = MEASURE[peer["objective"]]
                ppo.setdefault((e["world"], peer["objective"]), []).append(e["behaviours"][peer["objective"]][key])
    print("| world | arm | behaviour | ours | controller alone | best constant | PPO (its seeds) | ours − controller | ours − constant | ours − PPO |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for folder in args.sweeps:
        by_world: dict[str, list[dict]] = {}
        for e in evaluations(folder):
            by_world.setdefault(e["world"], []).append(e)
        for world, runs in sorted(by_world.items()):
            for behaviour, (key, fmt) in MEASURE.items():
                ours = [r["behaviours"][behaviour][key] for r in runs if r["behaviours"][behaviour]["reached"]]
                controller = runs[0]["behaviours"]["potential_field"][key]
                constant = runs[0]["behaviours"][f"constant_{behaviour}"][key]
                peer = ppo.get((world, behaviour), [])
                mean = float(np.mean(ours)) if ours else float("nan")
                diffs = [fmt.format(mean - other).replace(" s", "").replace(" m", "") if other is not None else "-"
                         for other in (controller, constant, float(np.mean(peer)) if peer else None)]
                print(f"| {world} | {folder.name} | {behaviour} | {interval(ours, fmt)} of {len(runs)} | {fmt.format(controller)} | "
                      f"{fmt.format(constant)} | {interval(peer, fmt)} | " + " | ".join(diffs) + " |")


if __name__ == "__main__":
    main()
