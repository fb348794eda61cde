"""What the transfer recipe carries from one world to another: per (trained on, evaluated on), the
held-out pairs over the seeds where all three arrive, where the paper's eight claims hold and where
each behaviour beats its own best constant by the margin, and each margin's per-seed mean (mean ±
95 % CI over the seeds) with the pairs that lose.

    python train/results/transfer-fresh/transfer_table.py train/results/transfer-fresh/evaluations/*.json \
        > train/results/transfer-fresh/transfer.md

Each file is an evaluation.json (the run's own world) or evaluation-<world>.json (`pmrobot evaluate
RUN --world OTHER`) of the sweep train/transfer-fresh.yaml's cells, seeds 40-42.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from pmrobot.experiments.runstats import ci95

RATES = ("all_arrive", "paper_claims", "energy_beats_best_constant_by_margin", "hasty_beats_best_constant_by_margin",
         "safe_beats_best_constant_by_margin")
MARGINS = (("energy_over_constant_pct", "%"), ("hasty_over_constant_pct", "%"), ("safe_over_constant_m", "m"))


def main(paths: list[Path]) -> None:
    groups: dict[tuple[str, str], list[dict]] = {}
    for path in paths:
        result = json.loads(path.read_text())
        groups.setdefault((result["trained_on"], result["world"]), []).append(result["tasks"]["summary"])
    print("| trained on | evaluated on | seeds | all arrive | the paper's claims | energy by margin | hasty by margin | safe by margin "
          "| energy over its constant [%] (losing pairs) | hasty over its constant [%] (losing pairs) | safe over its constant [m] (losing pairs) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (trained, evaluated), summaries in sorted(groups.items()):
        cells = [trained, evaluated + (" (its own)" if trained == evaluated else ""), str(len(summaries))]
        for rate in RATES:
            held, of = sum(s[rate]["held"] for s in summaries), sum(s[rate]["of"] for s in summaries)
            cells.append(f"{held}/{of}")
        for key, _ in MARGINS:
            means = np.asarray([s["margins"][key]["mean"] for s in summaries if s["margins"][key]["n"]])
            losses, pairs = sum(s["margins"][key].get("losses", 0) for s in summaries), sum(s["margins"][key]["n"] for s in summaries)
            cells.append(f"{means.mean():+.2f} ± {float(ci95(means)):.2f} ({losses} of {pairs})")
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main([Path(p) for p in sys.argv[1:]])
