"""Issue 42's nine-worlds bar for the actor-critic, world by world: of each world's runs, how many
arrive with all three behaviours, hold the paper's claims, and count by the bar's rule per behaviour
(beats its best constant by the margin, or is within the margin of the optimum), whether the world
passes (all of it in at least 4 of 5 seeds), and safe's least distance from danger beside the stock
PPO's on the safe reward alone (issue 41's side by side, seeds 80-84) where it ran. Trains nothing:

    python train/studies/actor-critic/worlds_table.py runs/ac-report runs/ac-worlds --peers runs/peers-paper runs/peers-worlds \
        > train/results/actor-critic/worlds.md
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np

from pmrobot.experiments.evaluation.stats import ci95

CLAIMS = ("all_reach", "energy_least_energy", "hasty_fastest", "safe_least_danger", "safe_slower_than_hasty",
          "energy_beats_controller", "hasty_beats_controller", "safe_beats_controller")
BEHAVIOURS = ("energy", "hasty", "safe")


def evaluations(sweeps: list[Path]) -> list[dict]:
    return [json.loads(p.read_text()) for s in sweeps for p in sorted(s.glob("cells/*/evaluation.json"))]


def safe_figure(results: list[dict]) -> str:
    d = np.array([r["behaviours"]["safe"]["min_danger_distance_m"] for r in results])
    contacts = sum(r["behaviours"]["safe"]["collisions"] for r in results)
    half = float(ci95(d)) if len(d) > 1 else 0.0
    return f"{d.mean():.2f} ± {half:.2f} (n={len(d)}{f', {contacts} contacts' if contacts else ''})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweeps", nargs="+", type=Path)
    parser.add_argument("--peers", nargs="*", type=Path, default=[])
    args = parser.parse_args()
    ours: dict[str, list[dict]] = defaultdict(list)
    for r in evaluations(args.sweeps):
        ours[r["world"]].append(r)
    ppo: dict[str, list[dict]] = defaultdict(list)
    for r in evaluations(args.peers):
        if r["peer"]["algo"] == "ppo" and r["peer"]["objective"] == "safe":
            ppo[r["world"]].append(r)
    print("# The vector actor-critic on the shipped worlds\n")
    print("Made by `python train/studies/actor-critic/worlds_table.py " + " ".join(map(str, args.sweeps)) + " --peers "
          + " ".join(map(str, args.peers)) + "`. `train/actor-critic.yaml`, 4,000 trials, last snapshots; the paper world's runs are the "
          "report's (seeds 70-74), the other worlds' seeds 80-84. A world passes when all three arrive, the paper's claims hold and "
          "every behaviour counts by the bar's rule in at least 4 of 5 seeds. Safe: least distance from danger [m], mean ± 95 % CI; "
          "PPO: Stable-Baselines3's PPO on the safe reward alone, 200,000 steps, seeds 80-84 (issue 41's side by side).\n")
    print("| world | seeds | all three arrive | claims hold | energy counts | hasty counts | safe counts | passes | safe, ours [m] | safe's best constant | safe, PPO [m] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    passed = 0
    for world in sorted(ours):
        rs = ours[world]
        n = len(rs)
        arrive = sum(r["orderings"]["all_reach"] for r in rs)
        claims = sum(all(r["orderings"][c] for c in CLAIMS) for r in rs)
        counts = {b: sum(bool(r["orderings"].get(f"{b}_beats_constant_or_near_optimum")) for r in rs) for b in BEHAVIOURS}
        every = sum(all(r["orderings"][c] for c in CLAIMS) and all(r["orderings"].get(f"{b}_beats_constant_or_near_optimum") for b in BEHAVIOURS) for r in rs)
        ok = n >= 5 and every >= 4
        passed += ok
        constant = rs[0]["behaviours"]["constant_safe"]["min_danger_distance_m"]
        print(f"| {world} | {n} | {arrive}/{n} | {claims}/{n} | {counts['energy']}/{n} | {counts['hasty']}/{n} | {counts['safe']}/{n} | "
              f"{'yes' if ok else 'no'} ({every}/{n}) | {safe_figure(rs)} | {constant:.2f} | {safe_figure(ppo[world]) if ppo.get(world) else '-'} |")
    print(f"\n{passed} of {len(ours)} worlds pass (the bar: 7 of 9).")


if __name__ == "__main__":
    main()
