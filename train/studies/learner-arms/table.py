"""Issue 42's arms side by side: each arm's last snapshot on the paper world, seed by seed and as
mean ± 95 % CI (Student t, n = the seeds found), in absolute figures against the same best constant
and optimum (the arms share train/learned.yaml's fields, so they share its constants), with the env
steps each run took. Trains nothing; reads the sweep folders:

    python train/studies/learner-arms/table.py runs/arms-baseline runs/arms-heads ... > train/results/learner-arms/paper-design.md
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np

from pmrobot.experiments.evaluation.stats import ci95


def interval(values: list[float], digits: int) -> str:
    if len(values) < 2:
        return f"{values[0]:.{digits}f}" if values else "-"
    return f"{np.mean(values):.{digits}f} ± {float(ci95(np.array(values))):.{digits}f}"


def env_steps(run: Path) -> int:
    with open(run / "metrics.csv", newline="") as f:
        return sum(int(r["steps"]) for r in csv.DictReader(f))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweeps", nargs="+", type=Path)
    args = parser.parse_args()
    print("# The learner's arms on the paper world, design seeds\n")
    print("Made by `python train/studies/learner-arms/table.py " + " ".join(str(s) for s in args.sweeps) + "`. "
          "Each cell: `train/learned.yaml` with the changes its sweep file in `train/studies/learner-arms/` names (round 1: one each; the actor-critic arm is `train/actor-critic.yaml`), 1000 trials unless it says more, last "
          "snapshot. Energy: the energy behaviour's energy; hasty: the hasty behaviour's time [s]; safe: the safe behaviour's least "
          "distance from danger [m] (time inside danger and contacts in brackets where not zero). All arrive unless marked. "
          "Mean ± 95 % CI over the seeds (Student t), n in the first column.\n")
    rows, constants = [], None
    for sweep in (s for s in args.sweeps if s.is_dir()):
        cells = sorted(p.parent for p in sweep.glob("cells/*/evaluation.json"))
        energy, hasty, safe, steps, per_seed, contacts, arrive = [], [], [], [], [], 0, 0
        for cell in cells:
            ev = json.loads((cell / "evaluation.json").read_text())
            b = ev["behaviours"]
            constants = constants or (b["constant_energy"]["energy"], b["constant_hasty"]["time_s"], b["constant_safe"]["min_danger_distance_m"],
                                      ev["optimum"]) if "constant_hasty" in b else constants
            energy.append(b["energy"]["energy"])
            hasty.append(b["hasty"]["time_s"])
            s = b["safe"]
            safe.append(s["min_danger_distance_m"])
            contacts += sum(b[k]["collisions"] > 0 for k in ("energy", "hasty", "safe"))
            arrive += all(b[k]["reached"] for k in ("energy", "hasty", "safe"))
            steps.append(env_steps(cell))
            note = []
            if s["danger_time_s"]:
                note.append(f"{s['danger_time_s']:.1f} s in")
            if s["collisions"]:
                note.append(f"{s['collisions']} contacts")
            per_seed.append(f"{s['min_danger_distance_m']:.2f}" + (f" ({', '.join(note)})" if note else "") + ("" if s["reached"] else " (not arrived)"))
        rows.append((sweep.name.removeprefix("arms-"), len(cells), arrive, contacts, interval(energy, 4), interval(hasty, 2), interval(safe, 2),
                     ", ".join(per_seed), f"{np.mean(steps):,.0f}" if steps else "-"))
    print("| arm (n seeds) | all three arrive | runs with a contact | energy | hasty [s] | safe [m] | safe, seed by seed [m] | env steps per run |")
    print("|---|---|---|---|---|---|---|---|")
    for arm, n, arrive, contacts, e, h, s, seeds, st in rows:
        print(f"| {arm} ({n}) | {arrive}/{n} | {contacts} | {e} | {h} | {s} | {seeds} | {st} |")
    if constants:
        e, h, s, opt = constants
        print(f"\nThe best constants: energy {e:.4f}, hasty {h:.1f} s, safe {s:.2f} m. The reference optimum "
              f"({opt['source']}): energy {opt['energy']['energy']:.4f}, hasty {opt['hasty']['time_s']:.1f} s, safe "
              f"{opt['safe']['min_danger_distance_m']:.2f} m.")


if __name__ == "__main__":
    main()
