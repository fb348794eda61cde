"""A refit's seconds for each net form (`learner.fit_net`: pair_input, heads) and each `fit_targets`,
on `train/learned.yaml`, at 10,000, 100,000 and the capacity of 500,000 stored transitions (stores of
random transitions of the recipe's shapes, `pmrobot.experiments.bench.refit_seconds`), in one run on
one core, with each row's ratio of the capacity to 10,000 and the heads' ratio to the pair input:

    python train/studies/scaling/refits_by_net.py -o train/results/scaling/refits-by-net.json
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
from pathlib import Path

import torch

from pmrobot.experiments.bench import refit_seconds
from pmrobot.files.atomic import atomic_write_text
from pmrobot.learn.config import load_config
from pmrobot.world import load_world

ROOT = Path(__file__).resolve().parents[3]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--out", type=Path, required=True)
    args = parser.parse_args()
    torch.set_num_threads(1)
    cfg, world = load_config(ROOT / "train" / "learned.yaml"), load_world(ROOT / "worlds" / "paper.yaml")
    seconds = {net: refit_seconds(world, dataclasses.replace(cfg, learner=dataclasses.replace(cfg.learner, fit_net=net)))
               for net in ("pair_input", "heads")}
    result = {"machine": f"{os.cpu_count()} cores", "seconds": seconds,
              "capacity_over_10k": {net: {t: s["500000"] / s["10000"] for t, s in by.items()} for net, by in seconds.items()},
              "heads_over_pair_input": {t: {n: seconds["heads"][t][n] / seconds["pair_input"][t][n] for n in seconds["heads"][t]} for t in seconds["heads"]}}
    atomic_write_text(args.out, json.dumps(result, indent=1) + "\n")
    for net, by in result["capacity_over_10k"].items():
        print(net, " ".join(f"{t}: {seconds[net][t]['10000']:.2f} s at 10k, {seconds[net][t]['500000']:.2f} s at 500k ({r:.2f}x)" for t, r in by.items()))


if __name__ == "__main__":
    main()
