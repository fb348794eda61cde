"""The general policy's tables: the runs' `evaluate --worlds` read-outs (evaluation-worlds-<label>.json),
per seed and over the seeds, beside the bar of the issue; and the training-maps curve.

    python train/studies/general/tables.py --label maps-2001 runs/general/report-seed6{0,1,2,3,4}
    python train/studies/general/tables.py --label worlds runs/general/report-seed6{0,1,2,3,4}            # the nine shipped worlds
    python train/studies/general/tables.py --label worlds --per-world runs/general/report-seed6{0,1,2,3,4}
    python train/studies/general/tables.py --label hand-maps runs/general/report-seed6{0,1,2,3,4}
    python train/studies/general/tables.py --label maps-2001 --curve train/results/general/curve.png \\
        10=runs/general/curve-10-seed6{0,1,2} 50=runs/general/curve-50-seed6{0,1,2} 200=runs/general/report-seed6{0,1,2}

Every rate is over the worlds the run never trained on; "n" counts seeds (one run a seed) and maps.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.evaluation.claims import RULE
from pmrobot.experiments.evaluation.stats import ci95

RATES = ("all_arrive", "paper_claims", *(f"{b}_{RULE}" for b in OBJECTIVES))
NAMES = {"all_arrive": "all three arrive", "paper_claims": "the paper's claims",
         **{f"{b}_{RULE}": f"{b} counts" for b in OBJECTIVES}}
BAR = {"all_arrive": 0.95, f"energy_{RULE}": 0.60, f"hasty_{RULE}": 0.60, f"safe_{RULE}": 0.50}
MARGINS = {"energy_over_constant_pct": "energy over its constant [%]", "hasty_over_constant_pct": "hasty over its constant [%]",
           "safe_over_constant_m": "safe over its constant [m]"}


def read(run: Path, label: str) -> dict:
    path = run / f"evaluation-worlds-{label}.json"
    if not path.exists():
        raise SystemExit(f"{path}: no such read-out (pmrobot evaluate {run} --worlds ...)")
    return json.loads(path.read_text())


def mean_ci(values, digits: int = 1, pct: bool = False) -> str:
    a = np.asarray(values, dtype=float) * (100 if pct else 1)
    return f"{a.mean():.{digits}f} ± {float(ci95(a)):.{digits}f}" if len(a) > 1 else f"{a.mean():.{digits}f}"


def table(results: list[dict]) -> list[str]:
    """One row per seed, then the mean over the seeds with its 95 % CI and the pooled count."""
    lines = ["| run | seed | maps trained on | unseen maps | " + " | ".join(NAMES[r] for r in RATES) + " | "
             + " | ".join(MARGINS.values()) + " |", "|" + "---|" * (4 + len(RATES) + len(MARGINS))]
    for r in results:
        s = r["summary"]
        lines.append(f"| {Path(r['run']).name} | {r['seed']} | {r['trained_on_worlds']} | {s['all_arrive']['of']} | "
                     + " | ".join(f"{s[k]['held']}/{s[k]['of']}" for k in RATES) + " | "
                     + " | ".join(f"{s['margins'][k]['mean']:+.2f} (median {s['margins'][k]['median']:+.2f})" for k in MARGINS) + " |")
    pooled = {k: (sum(r["summary"][k]["held"] for r in results), sum(r["summary"][k]["of"] for r in results)) for k in RATES}
    lines.append(f"| **over the seeds** (n = {len(results)}) | | | | " + " | ".join(
        f"{mean_ci([r['summary'][k]['rate'] for r in results], 0, pct=True)} % ({pooled[k][0]}/{pooled[k][1]})"
        + (f"; bar {100 * BAR[k]:.0f} %" if k in BAR else "") for k in RATES) + " | "
        + " | ".join(mean_ci([r["summary"]["margins"][k]["mean"] for r in results], 2) for k in MARGINS) + " |")
    return lines


def baselines(results: list[dict]) -> list[str]:
    """What learning adds over the controller alone on the same maps, per seed mean then over seeds."""
    keys = {"energy_over_controller_pct": "energy over the controller alone [%]", "hasty_over_controller_pct": "hasty over the controller alone [%]",
            "safe_over_controller_m": "safe farther from danger than the controller alone [m]"}
    lines = [f"| over the seeds (n = {len(results)}) | " + " | ".join(keys.values()) + " |", "|---|" + "---|" * len(keys)]
    lines.append("| mean ± 95 % CI | " + " | ".join(mean_ci([r["summary"]["over_controller"][k]["mean"] for r in results], 2) for k in keys) + " |")
    return lines


def per_world(results: list[dict]) -> list[str]:
    """One row per world over the seeds (n = runs): arrival, whether each behaviour counts by the bar's
    rule, its margin over its best constant (mean ± 95 % CI) and the share of the room it closed."""
    worlds: dict[str, list[dict]] = {}
    for r in results:
        for e in r["worlds"]:
            worlds.setdefault(e["world"], []).append(e)
    keys = {"energy": "energy_over_constant_pct", "hasty": "hasty_over_constant_pct", "safe": "safe_over_constant_m"}
    lines = ["| world | runs | all arrive | " + " | ".join(f"{b} counts | {b} over its constant | {b} room closed" for b in OBJECTIVES) + " |",
             "|---|---|---|" + "---|" * (3 * len(OBJECTIVES))]
    for name, entries in worlds.items():
        cells = [name, str(len(entries)), f"{sum(e['claims']['all_reach'] for e in entries)}/{len(entries)}"]
        for b in OBJECTIVES:
            cells.append(f"{sum(bool(e['claims'].get(f'{b}_{RULE}')) for e in entries)}/{len(entries)}")
            cells.append(mean_ci([e["margins"][keys[b]] for e in entries], 2))
            room = [e["room_closed"].get(b) for e in entries if e["room_closed"].get(b) is not None]
            cells.append(mean_ci(room, 2) if room else "-")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def curve(groups: list[tuple[int, list[dict]]], out: Path) -> list[str]:
    """The rates on unseen maps against the number of training maps, mean ± 95 % CI over the seeds."""
    from pmrobot.env.drawing import BEHAVIOUR_COLOURS, save_figure, subplots

    fig, ax = subplots(1, 1, figsize=(7.5, 4))
    maps = [m for m, _ in groups]
    lines = ["| maps trained on | seeds | " + " | ".join(NAMES[k] for k in RATES) + " |", "|---|---|" + "---|" * len(RATES)]
    for m, results in groups:
        lines.append(f"| {m} | {len(results)} | " + " | ".join(f"{mean_ci([r['summary'][k]['rate'] for r in results], 0, pct=True)} %" for k in RATES) + " |")
    colours = {"all_arrive": "black", "paper_claims": "tab:gray", **{f"{b}_{RULE}": BEHAVIOUR_COLOURS[b] for b in OBJECTIVES}}
    for j, k in enumerate(RATES):
        dodge = [m * 1.04 ** (j - 2) for m in maps]  # the series side by side, so that their bars do not hide each other
        means = [100 * np.mean([r["summary"][k]["rate"] for r in results]) for _, results in groups]
        halves = [100 * float(ci95(np.array([r["summary"][k]["rate"] for r in results]))) if len(results) > 1 else 0.0 for _, results in groups]
        ax.errorbar(dodge, means, yerr=halves, marker="o", capsize=3, color=colours[k], label=NAMES[k])
    ax.set_xscale("log")
    ax.set_xticks(maps, [str(m) for m in maps])
    ax.set_xlabel("generated maps trained on (same trials)")
    ax.set_ylabel("share of unseen maps [%]")
    ax.set_ylim(0, 100)
    n = {len(results) for _, results in groups}
    ax.set_title(f"unseen maps against training maps (mean ± 95 % CI over {'/'.join(map(str, sorted(n)))} seeds)", fontsize=9)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.tight_layout()
    save_figure(fig, out)
    return lines


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--label", required=True, help="the read-out's name: evaluation-worlds-<label>.json")
    p.add_argument("--curve", metavar="OUT.png", help="the training-maps curve: runs given as MAPS=DIR")
    p.add_argument("--per-world", action="store_true", help="one row per world over the runs")
    p.add_argument("runs", nargs="+")
    args = p.parse_args()
    if args.curve:
        groups: dict[int, list[dict]] = {}
        for spec in args.runs:
            m, _, run = spec.partition("=")
            groups.setdefault(int(m), []).append(read(Path(run), args.label))
        print("\n".join(curve(sorted(groups.items()), Path(args.curve))))
        return
    results = [read(Path(run), args.label) for run in args.runs]
    if args.per_world:
        print("\n".join(per_world(results)))
        return
    print("\n".join(table(results)))
    print()
    print("\n".join(baselines(results)))


if __name__ == "__main__":
    main()
