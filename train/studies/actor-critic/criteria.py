"""Issue 42's bar on one world, in numbers: the vector actor-critic's runs (a sweep folder of ours)
against the stock PPO's (a sweep folder of peers, one objective a cell) on the same seeds, last
snapshots. Safe keeps at least PPO's distance minus 0.1 m, with a 95 % half-width of at most 0.3 m
and no contacts; energy uses at most 2 % more than PPO's; hasty takes at most 5 % longer; and our
runs use at most the env steps of the three PPOs together. Also each behaviour's margin over the
controller alone and over the best constant. Trains nothing:

    python train/studies/actor-critic/criteria.py runs/ac-report runs/ac-ppo-300k > train/results/actor-critic/criteria.md
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np

from pmrobot.experiments.evaluation.stats import ci95

KEYS = {"energy": ("energy", "{:.4f}"), "hasty": ("time_s", "{:.2f} s"), "safe": ("min_danger_distance_m", "{:.2f} m")}


def cells(sweep: Path) -> list[tuple[dict, Path]]:
    return [(json.loads((c / "evaluation.json").read_text()), c) for c in sorted((sweep / "cells").iterdir()) if (c / "evaluation.json").exists()]


def steps(cell: Path, ev: dict) -> int:
    if ev.get("peer"):
        return int(ev["peer"]["env_steps"])
    with open(cell / "metrics.csv", newline="") as f:
        return sum(int(r["steps"]) for r in csv.DictReader(f))


def spread(values) -> str:
    a = np.asarray(values, dtype=float)
    return f"{a.mean():.4g} ± {float(ci95(a)) if len(a) > 1 else 0.0:.2g} (n={len(a)})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("ours", type=Path)
    parser.add_argument("peers", type=Path)
    args = parser.parse_args()
    ours = {ev["seed"]: (ev, c) for ev, c in cells(args.ours)}
    peers: dict[str, dict[int, tuple[dict, Path]]] = {}
    for ev, c in cells(args.peers):
        peers.setdefault(ev["peer"]["objective"], {})[ev["seed"]] = (ev, c)
    seeds = sorted(set(ours).intersection(*(set(p) for p in peers.values())))
    print(f"# Issue 42's bar: {args.ours} against {args.peers}\n")
    print(f"Made by `python train/studies/actor-critic/criteria.py {args.ours} {args.peers}`. Seeds {', '.join(map(str, seeds))} "
          f"(n = {len(seeds)}), last snapshots; mean ± 95 % CI (Student t).\n")
    print("| seed | " + " | ".join(f"{o} ours | {o} PPO" for o in KEYS) + " | contacts (ours) | env steps ours | env steps, three PPOs |")
    print("|---|" + "---|" * (2 * len(KEYS) + 3))
    figures = {o: ([], []) for o in KEYS}
    contacts, own_steps, peer_steps = [], [], []
    for seed in seeds:
        ev, cell = ours[seed]
        row = [str(seed)]
        for o, (key, fmt) in KEYS.items():
            mine, theirs = ev["behaviours"][o], peers[o][seed][0]["behaviours"][o]
            figures[o][0].append(mine[key] if mine["reached"] else np.nan)
            figures[o][1].append(theirs[key] if theirs["reached"] else np.nan)
            row += [fmt.format(mine[key]) + ("" if mine["reached"] else " (not arrived)"), fmt.format(theirs[key]) + ("" if theirs["reached"] else " (not arrived)")]
        contacts.append(sum(ev["behaviours"][o]["collisions"] for o in KEYS))
        own_steps.append(steps(cell, ev))
        peer_steps.append(sum(steps(peers[o][seed][1], peers[o][seed][0]) for o in KEYS))
        print("| " + " | ".join(row + [str(contacts[-1]), f"{own_steps[-1]:,}", f"{peer_steps[-1]:,}"]) + " |")
    e_ours, e_ppo = (np.mean(v) for v in figures["energy"])
    h_ours, h_ppo = (np.mean(v) for v in figures["hasty"])
    s_ours, s_ppo = (np.array(v) for v in figures["safe"])
    half = float(ci95(s_ours)) if len(s_ours) > 1 else float("nan")
    safe_contacts = sum(ours[s][0]["behaviours"]["safe"]["collisions"] for s in seeds)
    checks = [
        ("safe keeps at least PPO's distance minus 0.1 m", s_ours.mean() >= s_ppo.mean() - 0.1, f"{spread(s_ours)} m against PPO's {spread(s_ppo)} m"),
        ("safe's 95 % half-width at most 0.3 m", half <= 0.3, f"{half:.2f} m"),
        ("safe without contacts", safe_contacts == 0, f"{safe_contacts} contacts over {len(seeds)} runs"),
        ("energy at most 2 % above PPO's", e_ours <= 1.02 * e_ppo, f"{spread(figures['energy'][0])} against {spread(figures['energy'][1])}: {100 * (e_ours / e_ppo - 1):+.1f} %"),
        ("hasty at most 5 % longer than PPO", h_ours <= 1.05 * h_ppo, f"{spread(figures['hasty'][0])} s against {spread(figures['hasty'][1])} s: {100 * (h_ours / h_ppo - 1):+.1f} %"),
        ("env steps at most the three PPOs'", max(own_steps) <= min(peer_steps), f"ours {min(own_steps):,} to {max(own_steps):,}; three PPOs {min(peer_steps):,} to {max(peer_steps):,}"),
    ]
    print("\n| criterion | holds | figures |\n|---|---|---|")
    for name, ok, said in checks:
        print(f"| {name} | {'yes' if ok else 'no'} | {said} |")
    print("\nOurs beside the policies that need no learning (each behaviour's figure minus the controller alone's and minus its best "
          "constant's, per seed; energy in %, hasty in s, safe in m; mean ± 95 % CI, n):\n")
    print("| behaviour | over the controller alone | over its best constant |\n|---|---|---|")
    for o, (key, _) in KEYS.items():
        alone, const = [], []
        for seed in seeds:
            b = ours[seed][0]["behaviours"]
            mine, pf, c = b[o][key], b["potential_field"][key], b[f"constant_{o}"][key]
            if o == "energy":
                alone.append(100 * (pf - mine) / pf)
                const.append(100 * (c - mine) / c)
            elif o == "hasty":
                alone.append(pf - mine)
                const.append(c - mine)
            else:
                alone.append(mine - pf)
                const.append(mine - c)
        unit = {"energy": "% less", "hasty": "s sooner", "safe": "m farther"}[o]
        print(f"| {o} | {spread(alone)} {unit} | {spread(const)} {unit} |")


if __name__ == "__main__":
    main()
