"""The held-out tasks of runs trained across a world's tasks, pair by pair: every pair's margin of each
behaviour over its own best constant, drawn as a strip per behaviour (a dot a pair, coloured by seed;
nothing averaged away, every loss visible), and the table of rates and margins per seed, over the best
constants and over the controller alone.

    python train/studies/tasks/margins.py train/results/tasks-fresh/evaluations/*.json \
        --out train/results/tasks-fresh/margins.png > train/results/tasks-fresh/margins.md

Each file is an evaluation.json of `pmrobot evaluate` (its "tasks" part); the kept ones are the
sweep train/studies/tasks/tasks-fresh.yaml's cells, seeds 40-44.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pmrobot.experiments.evaluation.claims import MARGINS  # noqa: E402
from pmrobot.experiments.evaluation.stats import ci95  # noqa: E402
from pmrobot.experiments.evaluation.tasks import CONTROLLER_KEYS, summarise  # noqa: E402

PANELS = (("energy_over_constant_pct", "energy", "energy saved over the best constant [%]", MARGINS["energy"]),
          ("hasty_over_constant_pct", "hasty", "time saved over the best constant [%]", MARGINS["hasty"]),
          ("safe_over_constant_m", "safe", "farther from danger than the best constant [m]", MARGINS["safe"]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    runs = []
    for path in args.files:
        result = json.loads(path.read_text())
        runs.append((f"seed {result['seed']}", result["world"], result["tasks"]))
    fig, axes = plt.subplots(1, len(PANELS), figsize=(13, 4.2))
    rng = np.random.default_rng(0)  # the strips' horizontal jitter only
    for ax, (key, behaviour, label, margin) in zip(axes, PANELS):
        for k, (name, _, tasks) in enumerate(runs):
            values = [p["margins"][key] for p in tasks["pairs"] if p["rows"][behaviour]["reached"]]
            ax.scatter(k + rng.uniform(-0.2, 0.2, len(values)), values, s=14, alpha=0.8, label=name)
        ax.axhline(0.0, color="black", linewidth=0.8)
        ax.axhline(margin, color="tab:gray", linestyle="--", linewidth=0.8, label=f"the margin ({margin:g})")
        ax.set_xticks(range(len(runs)), [name for name, _, _ in runs], fontsize=8)
        ax.set_ylabel(label, fontsize=9)
        ax.set_title(f"{behaviour}: each held-out pair against its own best constant", fontsize=9)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print("| seed | world | pairs | all arrive | the paper's claims | energy by margin | hasty by margin | safe by margin | "
          "energy over constant [%]: mean ± CI; median; min..max; losing pairs | hasty [%] | safe [m] | "
          "over the controller alone: energy [%], hasty [%], safe [m / s less in danger] (mean ± CI) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, world, tasks in runs:
        s = summarise(tasks["pairs"])
        rates = [f"{s[k]['held']}/{s[k]['of']}" for k in ("all_arrive", "paper_claims", "energy_beats_best_constant_by_margin",
                                                          "hasty_beats_best_constant_by_margin", "safe_beats_best_constant_by_margin")]
        cells = []
        for key, _, _, _ in PANELS:
            d = s["margins"][key]
            cells.append(f"{d['mean']:+.2f} ± {d['ci95']:.2f}; {d['median']:+.2f}; {d['min']:+.2f}..{d['max']:+.2f}; {d['losses']} of {d['n']}"
                         if d["n"] else "-")
        o = s["over_controller"]
        cells.append(", ".join(f"{o[k]['mean']:+.2f} ± {o[k]['ci95']:.2f}" for k in CONTROLLER_KEYS if k != "safe_danger_time_saved_over_controller_s")
                     + f" / {o['safe_danger_time_saved_over_controller_s']['mean']:+.2f} ± {o['safe_danger_time_saved_over_controller_s']['ci95']:.2f}")
        print(f"| {name} | {world} | {tasks['count']} | " + " | ".join(rates + cells) + " |")
    means = {key: [d["mean"] for _, _, t in runs if (d := summarise(t["pairs"])["margins"][key])["n"]] for key, _, _, _ in PANELS}
    print("\nOver the seeds, each seed's mean margin over its pairs' own constants (mean ± 95 % CI, n seeds): "
          + "; ".join(f"{behaviour} {np.mean(means[key]):+.2f} ± {float(ci95(np.array(means[key]))) if len(means[key]) > 1 else 0.0:.2f} "
                      f"(n = {len(means[key])})" for key, behaviour, _, _ in PANELS) + ".")


if __name__ == "__main__":
    main()
