"""Would keeping the best snapshot have helped? For every cell of the sweep folders given, the best
greedy rollout of each behaviour among those taken while training (evals.csv: every `eval_every`
trials, from the start), arriving without a contact, against that cell's best constant torque pair
(evaluation.json), by the issue's margins: energy 2 % less, time 5 % less, 0.5 m farther from danger
or 0.5 s less in it.

    python train/studies/online-learner/best_snapshots.py runs/learned-sweep runs/learned-standby ...
"""

import csv
import json
import sys
from collections import defaultdict
from pathlib import Path


def beats(behaviour: str, row: dict, constant: dict) -> bool:
    if behaviour == "energy":
        return float(row["energy"]) <= 0.98 * constant["energy"]
    if behaviour == "hasty":
        return float(row["time_s"]) <= 0.95 * constant["time_s"]
    return float(row["min_danger_distance_m"]) >= constant["min_danger_distance_m"] + 0.5 or float(row["danger_time_s"]) <= constant["danger_time_s"] - 0.5


def best(behaviour: str, rows: list[dict]) -> dict | None:
    clean = [r for r in rows if r["behaviour"] == behaviour and r["reached"] == "1" and r["collisions"] == "0"]
    key = {"energy": lambda r: float(r["energy"]), "hasty": lambda r: float(r["time_s"]), "safe": lambda r: (float(r["danger_time_s"]), -float(r["min_danger_distance_m"]))}[behaviour]
    return min(clean, key=key) if clean else None


def main(folders: list[str]) -> None:
    print("| sweep | arm | energy: last / best snapshot beats | hasty: last / best | safe: last / best | snapshots per behaviour |")
    print("|---|---|---|---|---|---|")
    for folder in folders:
        arms = defaultdict(list)
        for cell in sorted((Path(folder) / "cells").iterdir()):
            if (cell / "evaluation.json").exists():
                arms[cell.name.rsplit("-seed", 1)[0]].append(cell)
        for arm, cells in arms.items():
            counts, snapshots = {b: [0, 0] for b in ("energy", "hasty", "safe")}, 0
            for cell in cells:
                evaluation = json.loads((cell / "evaluation.json").read_text())
                rows = list(csv.DictReader((cell / "evals.csv").open()))
                snapshots = len({r["trial"] for r in rows})
                for b in counts:
                    constant = evaluation["behaviours"][f"constant_{b}"]
                    counts[b][0] += bool(evaluation["orderings"][f"{b}_beats_best_constant"] and beats(b, {k: str(v) for k, v in evaluation["behaviours"][b].items()}, constant)) if evaluation["behaviours"][b]["collisions"] == 0 else 0
                    top = best(b, rows)
                    counts[b][1] += bool(top and beats(b, top, constant))
            n = len(cells)
            print(f"| {Path(folder).name} | {arm} | {counts['energy'][0]}/{n} / {counts['energy'][1]}/{n} | {counts['hasty'][0]}/{n} / {counts['hasty'][1]}/{n} | {counts['safe'][0]}/{n} / {counts['safe'][1]}/{n} | {snapshots} |")


if __name__ == "__main__":
    main(sys.argv[1:])
