"""The fresh-seed bar of the fitted learner, per arm of one or more sweep folders, from each cell's
evaluation.json: the seeds where all three behaviours arrive, where the paper's claims hold, where
each behaviour counts by the bar's rule (it beats its best constant by the margin, energy 2 %, time
5 %, safe 0.5 m or 0.5 s, or it is within that margin of the reference optimum; the cell says how
many counted by the second half alone), and where all of these hold at once; then the margins over the best constants (where the behaviour arrives) and the gaps to
the reference optimum, and the margins over the controller alone, mean ± 95 % CI over the seeds (n
where fewer count), and each behaviour's share of the room from its constant to the optimum closed.

    python train/studies/fitted-fresh/bar_table.py runs/learned-ablation runs/learned-fresh > bar.md
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from pmrobot.experiments.evaluation.claims import RULE, bar_halves, learning_claims, room_closed
from pmrobot.experiments.evaluation.stats import ci95
from pmrobot.experiments.optimum.gaps import stored_optimum

PAPER_CLAIMS = ("all_reach", "energy_least_energy", "hasty_fastest", "safe_least_danger", "safe_slower_than_hasty",
                "energy_beats_controller", "hasty_beats_controller", "safe_beats_controller", "safe_beats_its_controller")


def mean_ci(values: list[float], of: int, digits: int = 1) -> str:
    a = np.asarray([v for v in values if v is not None and not np.isnan(v)], dtype=float)
    if not len(a):
        return "-"
    text = f"{a.mean():+.{digits}f}" + (f" ± {float(ci95(a)):.{digits}f}" if len(a) > 1 else "")
    return text + ("" if len(a) == of else f" (n={len(a)})")


def fmt(x, digits: int = 1) -> str:
    return "-" if x is None else f"{x:+.{digits}f}"


def arms(folders: list[Path]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for folder in folders:
        for path in sorted(folder.glob("cells/*/evaluation.json")):
            arm = path.parent.name.rsplit("-seed", 1)[0]
            out.setdefault(arm, []).append(json.loads(path.read_text()))
    return out


def claims(r: dict) -> dict:
    """The evaluation's claims, the margin tests recomputed from its metrics and optimum (so that
    evaluations made before the margin test read alike)."""
    optimum = stored_optimum(r)
    claims = {**r["orderings"], **learning_claims(r["behaviours"], optimum)}
    return {**claims, "halves": bar_halves(claims), "room_closed": room_closed(r["behaviours"], optimum)}


def row(arm: str, results: list[dict]) -> tuple[str, str]:
    n = len(results)
    o = [claims(r) for r in results]
    nan = float("nan")
    held = sum(all(x[c] for c in PAPER_CLAIMS) for x in o)
    by = {b: sum(x[f"{b}_{RULE}"] for x in o) for b in ("energy", "hasty", "safe")}
    near = {b: sum(x["halves"][b] == "near the optimum" for x in o) for b in by}
    every = sum(all(x[c] for c in PAPER_CLAIMS) and all(x[f"{b}_{RULE}"] for b in by) for x in o)
    counts = " | ".join(f"{by[b]}/{n}" + (f" ({near[b]} near the optimum)" if near[b] else "") for b in by)
    bar = f"| {arm} | {n} | {sum(x['all_reach'] for x in o)}/{n} | {held}/{n} | {counts} | **{every}/{n}** |"
    closed = "| " + arm + " | " + " | ".join(mean_ci([nan if x["room_closed"].get(b) is None else x["room_closed"][b] for x in o], n, 2) for b in by) + " |"
    b = [r["behaviours"] for r in results]

    def arrived(key: str, behaviour: str) -> list[float]:  # a margin counts only where the behaviour arrives
        return [r["learning_margins"][key] if x[behaviour]["reached"] else nan for r, x in zip(results, b)]

    hasty_pct = [100 * m / x["constant_hasty"]["time_s"] for m, x in zip(arrived("hasty_over_constant_s", "hasty"), b)]
    gaps = [r.get("optimum_gaps", {}) for r in results]

    def gap(name: str, key: str) -> list:
        return [g.get(name, {}).get(key) for g in gaps]

    c = b[0]
    # ... and over the controller alone (the other policy that needs no learning), where the behaviour arrives
    pf_energy = [100 * (x["potential_field"]["energy"] - x["energy"]["energy"]) / x["potential_field"]["energy"] if x["energy"]["reached"] else nan for x in b]
    pf_time = [x["potential_field"]["time_s"] - x["hasty"]["time_s"] if x["hasty"]["reached"] else nan for x in b]
    pf_danger = [x["potential_field"]["danger_time_s"] - x["safe"]["danger_time_s"] if x["safe"]["reached"] else nan for x in b]
    alone = f"| {arm} | {mean_ci(pf_energy, n)} | {mean_ci(pf_time, n)} | {mean_ci(pf_danger, n)} |"
    margins = (f"| {arm} | {mean_ci(arrived('energy_over_constant_pct', 'energy'), n)} | {mean_ci(hasty_pct, n)} | "
               f"{mean_ci(arrived('safe_over_constant_m', 'safe'), n, 2)} / {mean_ci(arrived('safe_danger_time_saved_s', 'safe'), n)} | "
               f"{c['constant_energy']['energy']:.4g}, {c['constant_hasty']['time_s']:.1f} s, {c['constant_safe']['min_danger_distance_m']:.2f} m "
               f"({c['constant_safe']['danger_time_s']:.1f} s) | {c['potential_field']['energy']:.4g}, {c['potential_field']['time_s']:.1f} s, "
               f"{c['potential_field']['danger_time_s']:.1f} s | {mean_ci(gap('energy', 'energy_pct'), n)} | {mean_ci(gap('hasty', 'time_pct'), n)} | "
               f"{mean_ci(gap('safe', 'safe_distance_m'), n, 2)} | {fmt(gaps[0].get('constant_energy', {}).get('energy_pct'))} % / "
               f"{fmt(gaps[0].get('constant_hasty', {}).get('time_pct'))} % / {fmt(gaps[0].get('constant_safe', {}).get('safe_distance_m'), 2)} m |")
    return bar, margins, alone, closed


def main(folders: list[str]) -> None:
    rows = [row(arm, results) for arm, results in arms([Path(f) for f in folders]).items()]
    print("| arm | seeds | all arrive | the paper's claims | energy counts | hasty counts | safe counts | all of these |")
    print("|---|---|---|---|---|---|---|---|")
    print("\n".join(r[0] for r in rows))
    print()
    print("| arm | energy over its constant [%] | hasty over its constant [%] | safe over its constant [m / s less in danger] | "
          "best constants (energy, hasty, safe) | controller alone (energy, time, danger time) | energy above the least [%] | "
          "hasty above the least time [%] | safe nearer danger than the safe optimum [m] | "
          "the best constants' gaps to the optimum (energy / time / safe) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(r[1] for r in rows))
    print()
    print("| arm | energy over the controller alone [%] | hasty over the controller alone [s] | safe: less time in danger than the controller alone [s] |")
    print("|---|---|---|---|")
    print("\n".join(r[2] for r in rows))
    print()
    print("| arm | energy: share of the room closed | hasty | safe |")
    print("|---|---|---|---|")
    print("\n".join(r[3] for r in rows))


if __name__ == "__main__":
    main(sys.argv[1:])
