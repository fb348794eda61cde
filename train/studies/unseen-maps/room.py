"""Judged on maps never seen, by the bar's rule, split by whether the best constant leaves room: for each
cell (map and seed) and behaviour, whether the best constant is already within the margin of the
reference optimum (no room: then only the optimum's half of the rule can count) and whether the
behaviour counts (beats its constant by the margin, or is within the margin of the optimum). Then the
totals per behaviour, with and without room, and every cell's margins over its best constant and the
controller alone.

    python train/studies/unseen-maps/room.py runs/unseen-maps
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.evaluation.claims import PREFIX, RULE, by_margin, learning_claims, learning_margins
from pmrobot.experiments.optimum.gaps import stored_optimum


def cell_rows(folder: Path) -> list[dict]:
    rows = []
    for path in sorted(folder.glob("cells/*/evaluation.json")):
        r = json.loads(path.read_text())
        optimum = stored_optimum(r)
        if optimum is None:
            raise SystemExit(f"{path}: evaluated without an optimum; evaluate it with --optimum (the study's README)")
        b = r["behaviours"]
        claims = learning_claims(b, optimum)
        row = {"world": r["world"], "seed": r["seed"], "arrive": all(b[o]["reached"] for o in OBJECTIVES), "margins": learning_margins(b),
               "controller": b["potential_field"]}
        for o in OBJECTIVES:
            row[o] = {"room": not by_margin(o, b[PREFIX + o], optimum[o], sign=-1), "counts": claims[f"{o}_{RULE}"],
                      "by_margin": claims[f"{o}_beats_best_constant_by_margin"]}
        row["behaviours"] = b
        rows.append(row)
    return rows


def mark(cell: dict) -> str:
    return ("counts" if cell["counts"] else "no") + ("" if cell["room"] else " (no room)")


def main(folder: str) -> int:
    rows = cell_rows(Path(folder))
    lines = [
        "| map | seed | all arrive | energy | hasty | safe | energy over its constant / the controller alone [%] | hasty over its constant / the controller alone [s] | safe over its constant [m] / less time in danger than the controller alone [s] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        m, b, pf = r["margins"], r["behaviours"], r["controller"]
        energy_pf = 100 * (pf["energy"] - b["energy"]["energy"]) / pf["energy"]
        lines.append(
            f"| {r['world']} | {r['seed']} | {'yes' if r['arrive'] else 'no'} | " + " | ".join(mark(r[o]) for o in OBJECTIVES)
            + f" | {m['energy_over_constant_pct']:+.1f} / {energy_pf:+.1f} | {m['hasty_over_constant_s']:+.1f} / {pf['time_s'] - b['hasty']['time_s']:+.1f}"
            f" | {m['safe_over_constant_m']:+.2f} / {pf['danger_time_s'] - b['safe']['danger_time_s']:+.1f} |"
        )
    lines += ["", "| behaviour | counts where the constant leaves room | counts where it does not |", "|---|---|---|"]
    for o in OBJECTIVES:
        room = [r[o]["counts"] for r in rows if r[o]["room"]]
        none = [r[o]["counts"] for r in rows if not r[o]["room"]]
        lines.append(f"| {o} | {sum(room)} of {len(room)} | {sum(none)} of {len(none)} |")
    lines += ["", f"All three arrive in {sum(r['arrive'] for r in rows)} of {len(rows)} runs."]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1])) if len(sys.argv) == 2 else sys.exit(__doc__)
