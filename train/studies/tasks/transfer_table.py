"""What the transfer recipe carries from one world to another: per (trained on, evaluated on), the
held-out pairs over the seeds where all three arrive, where the paper's eight claims hold and where
each behaviour beats its own best constant by the margin, and each margin's per-seed mean (mean ±
95 % CI over the seeds) with the pairs that lose, over the best constants and over the controller
alone (the table of `pmrobot report`'s held-out tasks, `pmrobot.experiments.campaigns.report.held_out_cells`).

    python train/studies/tasks/transfer_table.py train/results/transfer-fresh/evaluations/*.json \
        > train/results/transfer-fresh/transfer.md

Each file is an evaluation.json (the run's own world) or evaluation-<world>.json (`pmrobot evaluate
RUN --world OTHER`) of the sweep train/studies/tasks/transfer-fresh.yaml's cells, seeds 40-42.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from pmrobot.experiments.campaigns.report import HELD_OUT_HEAD, held_out_cells


def main(paths: list[Path]) -> None:
    groups: dict[tuple[str, str], list[dict]] = {}
    for path in paths:
        result = json.loads(path.read_text())
        groups.setdefault((result["trained_on"], result["world"]), []).append(result["tasks"])
    head = ["trained on", "evaluated on", "seeds", *HELD_OUT_HEAD]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for (trained, evaluated), results in sorted(groups.items()):
        cells = [trained, evaluated + (" (its own)" if trained == evaluated else ""), str(len(results)), *held_out_cells(results)]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main([Path(p) for p in sys.argv[1:]])
