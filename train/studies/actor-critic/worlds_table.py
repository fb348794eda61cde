"""Issue 42's nine-worlds bar for the actor-critic, world by world: of each world's runs, how many
arrive with all three behaviours, hold the paper's claims, and count by the bar's rule per behaviour
(beats its best constant by the margin, or is within the margin of the optimum), whether the world
passes (all of it in at least 4 of 5 seeds), and each behaviour's figures beside the stock PPO's on that
objective's reward alone (issue 41's side by side, seeds 80-84), with PPO's own count by the same rule: a
world no PPO passes by its counts is above the yardstick. Trains nothing:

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


KEYS = {"energy": ("energy", "{:.4f}"), "hasty": ("time_s", "{:.1f} s"), "safe": ("min_danger_distance_m", "{:.2f} m")}


def figure(results: list[dict], behaviour: str) -> str:
    """'mean ± 95 % CI (n, contacts)' of a behaviour's own measure over the runs where it arrives."""
    key, fmt = KEYS[behaviour]
    arrived = [r["behaviours"][behaviour] for r in results if r["behaviours"][behaviour]["reached"]]
    if not arrived:
        return f"none of {len(results)} arrive"
    d = np.array([b[key] for b in arrived])
    contacts = sum(b["collisions"] for b in arrived)
    half = float(ci95(d)) if len(d) > 1 else 0.0
    return f"{fmt.format(d.mean())} ± {fmt.format(half)} (n={len(d)}{f' of {len(results)}' if len(d) < len(results) else ''}{f', {contacts} contacts' if contacts else ''})"


def mean_arrived(results: list[dict], behaviour: str) -> float | None:
    """The mean of a behaviour's own measure over the runs where it arrives (None if none does)."""
    key = KEYS[behaviour][0]
    values = [r["behaviours"][behaviour][key] for r in results if r["behaviours"][behaviour]["reached"]]
    return float(np.mean(values)) if values else None


def margin(behaviour: str, mine: float | None, other: float | None) -> str:
    """ours − other: energy in % of the other, time in s, distance from danger in m."""
    if mine is None or other is None:
        return "-"
    if behaviour == "energy":
        return f"{100 * (mine - other) / other:+.1f} %"
    return f"{mine - other:+.2f} s" if behaviour == "hasty" else f"{mine - other:+.2f} m"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweeps", nargs="+", type=Path)
    parser.add_argument("--peers", nargs="*", type=Path, default=[])
    args = parser.parse_args()
    ours: dict[str, list[dict]] = defaultdict(list)
    for r in evaluations(args.sweeps):
        ours[r["world"]].append(r)
    ppo: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in evaluations(args.peers):
        if r["peer"]["algo"] == "ppo":
            ppo[r["world"], r["peer"]["objective"]].append(r)
    print("# The vector actor-critic on the shipped worlds\n")
    print("Made by `python train/studies/actor-critic/worlds_table.py " + " ".join(map(str, args.sweeps)) + " --peers "
          + " ".join(map(str, args.peers)) + "`. `train/actor-critic.yaml`, 4,000 trials, last snapshots; the paper world's runs are the "
          "report's (seeds 70-74), the other worlds' seeds 80-84. A world passes when all three arrive, the paper's claims hold and "
          "every behaviour counts by the bar's rule in at least 4 of 5 seeds.\n")
    print("| world | seeds | all three arrive | claims hold | energy counts | hasty counts | safe counts | passes |")
    print("|---|---|---|---|---|---|---|---|")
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
        print(f"| {world} | {n} | {arrive}/{n} | {claims}/{n} | {counts['energy']}/{n} | {counts['hasty']}/{n} | {counts['safe']}/{n} | "
              f"{'yes' if ok else 'no'} ({every}/{n}) |")
    print(f"\n{passed} of {len(ours)} worlds pass (the bar: 7 of 9).\n")
    print("The stock PPO by the same rule, one PPO per objective on its reward alone (seeds 80-84): how many of its seeds arrive and "
          "count. The paper's claims compare the behaviours of one run, which three separate PPOs do not share, so a world PPO "
          "passes here passes by its counts alone: an upper bound on the bar.\n")
    print("| world | energy counts | hasty counts | safe counts | passes by its counts |")
    print("|---|---|---|---|---|")
    ppo_passed, ppo_worlds = 0, 0
    for world in sorted({w for w, _ in ppo}):
        cells = [ppo.get((world, b), []) for b in BEHAVIOURS]
        counted = [sum(bool(r["behaviours"][b]["reached"] and r["orderings"].get(f"{b}_beats_constant_or_near_optimum")) for r in rs)
                   for b, rs in zip(BEHAVIOURS, cells)]
        complete = all(len(rs) >= 5 for rs in cells)
        ok = complete and all(c >= 4 for c in counted)
        ppo_passed += ok
        ppo_worlds += complete
        verdict = ("yes" if ok else "no") if complete else "not all run"
        print(f"| {world} | " + " | ".join(f"{c}/{len(rs)}" if rs else "-" for c, rs in zip(counted, cells)) + f" | {verdict} |")
    print(f"\nPPO passes {ppo_passed} of the {ppo_worlds} worlds where all three of its objectives ran.\n")
    print("Each behaviour's own measure (energy; time [s]; least distance from danger [m]) over the runs where it arrives, mean ± 95 % CI, "
          "beside its best constant, the reference optimum, and Stable-Baselines3's PPO on that objective's reward alone (200,000 steps, "
          "seeds 80-84: issue 41's side by side) where it ran:\n")
    print("Margins are of the means over the seeds that arrive (ours minus the other; a difference inside the two intervals is not a finding):\n")
    print("| world | behaviour | controller alone | best constant | optimum | ours | PPO | ours − controller | ours − constant | ours − PPO |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for world in sorted(ours):
        rs = ours[world]
        for b, (key, fmt) in KEYS.items():
            optimum = (rs[0].get("optimum") or {}).get(b)
            peers = ppo.get((world, b))
            controller, constant = rs[0]["behaviours"]["potential_field"][key], rs[0]["behaviours"][f"constant_{b}"][key]
            mine = mean_arrived(rs, b)
            theirs = mean_arrived(peers, b) if peers else None
            print(f"| {world} | {b} | {fmt.format(controller)} | {fmt.format(constant)} | {fmt.format(optimum[key]) if optimum else '-'} | "
                  f"{figure(rs, b)} | {figure(peers, b) if peers else '-'} | {margin(b, mine, controller)} | {margin(b, mine, constant)} | "
                  f"{margin(b, mine, theirs)} |")


if __name__ == "__main__":
    main()
