"""The learning pin: a short run of the shipped `train/learned.yaml` whose figures this test holds.

Any change that moves what the fitted learner learns (its targets, its net, the environment's rewards
or physics, the kernels numpy and torch run) changes these bytes and fails here. When a change is
meant to move behaviour, update PIN in a commit that says so, and re-run the kept tables it touches.
The run is bit-exact on x86-64 machines with AVX2 while `pmrobot.kernels` holds the libraries' kernels
(docs/reproducibility.md)."""

import dataclasses
import hashlib

import torch

from pmrobot.kernels import PINS, held
from pmrobot.learn.config import load_config
from pmrobot.learn.runfolder import read_csv
from pmrobot.learn.training import train
from tests.paths import ROOT

PIN = "ca55a4accfea2bba"
"""sha256 (first 16 hex digits) of the run's evals.csv, metrics.csv and net weights"""
LAST_EVAL = {"energy": (383, "1", "0.0"), "hasty": (78, "1", "0.136398"), "safe": (263, "1", "0.0")}
"""the last greedy evaluation, per behaviour: (steps, reached, min_danger_distance_m), to read in a failure"""


def fingerprint(run) -> str:
    digest = hashlib.sha256((run / "evals.csv").read_bytes() + (run / "metrics.csv").read_bytes())
    net = torch.load(run / "model.pt", weights_only=True)["net"]
    for name in sorted(net):
        digest.update(name.encode() + net[name].numpy().tobytes())
    return digest.hexdigest()[:16]


def test_a_short_run_of_the_shipped_recipe_learns_what_it_learned_when_pinned(tmp_path):
    assert held() == PINS, "the suite must hold the kernels (tests/conftest.py imports pmrobot first), else the pin moves with the CPU"
    cfg = load_config(ROOT / "train" / "learned.yaml")
    cfg = dataclasses.replace(cfg, seed=7, trials=24, eval_every=12, checkpoint_every=24,
                              learner=dataclasses.replace(cfg.learner, fit_every=6))
    run = train(str(ROOT / "worlds" / "paper.yaml"), cfg, tmp_path / "pin")
    last = {r["behaviour"]: (int(r["steps"]), r["reached"], r["min_danger_distance_m"]) for r in read_csv(run / "evals.csv") if r["trial"] == "24"}
    assert (fingerprint(run), last) == (PIN, LAST_EVAL), (
        "the fitted learner's behaviour changed: if meant, set PIN and LAST_EVAL to the values on the left "
        "in a commit that says so, and re-run the kept tables it touches")
