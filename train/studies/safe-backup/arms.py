"""The arms of several sweep folders side by side on the share of the room closed: per arm and
behaviour the interquartile mean over worlds and seeds with its 95 % stratified bootstrap interval, and
between every two arms the probability of improvement (rliable, the `stats` extra; `pmrobot report`
does the same within one sweep). Cells are read from each folder's cells/*/evaluation.json, ordered by
seed, so that two arms of the same seeds are compared seed by seed.

    python train/studies/safe-backup/arms.py runs/safe-backup-sum runs/safe-backup-maximin
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from pmrobot.experiments.campaigns.report import aggregate_lines
from pmrobot.experiments.evaluation.claims import room_closed
from pmrobot.experiments.optimum.gaps import stored_optimum

OBJECTIVES = ("energy", "hasty", "safe")


def by_arm(folders: list[Path]) -> dict[str, dict[str, dict[str, list]]]:
    out: dict[str, dict[str, dict[str, list]]] = {}
    cells = sorted((p for f in folders for p in f.glob("cells/*/evaluation.json")), key=lambda p: json.loads(p.read_text())["seed"])
    for path in cells:
        r = json.loads(path.read_text())
        arm = path.parent.name.rsplit("-seed", 1)[0][len(r["world"]) + 1:]
        closed = room_closed(r["behaviours"], stored_optimum(r))
        for b in OBJECTIVES:
            out.setdefault(arm, {}).setdefault(b, {}).setdefault(r["world"], []).append(closed.get(b))
    return out


if __name__ == "__main__":
    print("\n".join(aggregate_lines(by_arm([Path(f) for f in sys.argv[1:]]), reps=5000)))
