"""What each speed optimisation of issue 4 gained: the README's table, measured in one run.

    python benchmarks/gains.py [ROUNDS]   (about 1 minute a round, default 3; needs this repository's git history)

Each commit of the table is checked out into a temporary git worktree and measured there, one core,
in a fresh process: environment steps/s under the potential field alone, and training steps/s of
6 trials through `run_episode` (both exist, with these signatures, in every commit listed), median
of repeats. The trees are measured in turn, round after round, and each figure is the median over
rounds, so that the machine's slow and fast spells fall on every tree alike. Rates are printed
with their ratio to the baseline tree of the same run.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STEPS = [
    ("3e131fc", "baseline"),
    ("d052747", "one pymunk step per control step away from solids"),
    ("33db8ac", "batched Q-net: one product for Q(s, a) and the grid at s'"),
    ("8857a39", "pymunk's C calls for region distances and the wheel callbacks"),
    ("005820b", "... for wheel terrain, the contact check and the read-outs"),
    ("e2917fe", "NamedTuples for read-outs and outcomes, cached region indices, polygon edges prepared once"),
    ("HEAD", "all together, as checked out"),
]

MEASURE = r"""
import json, statistics, sys, time
sys.path.insert(0, sys.argv[1])
import numpy as np, torch
torch.set_num_threads(1)
from pmrobot.config import load_config
from pmrobot.env import WorldEnv
from pmrobot.training import schedule
try:
    from pmrobot.rollouts import make_learner, run_episode
except ImportError:  # commits before the rollout engine had its own module
    from pmrobot.training import make_learner, run_episode

root, recipe = sys.argv[1], sys.argv[2]
cfg = load_config(f"{root}/train/{recipe}.yaml")
env = WorldEnv(f"{root}/worlds/paper.yaml", cfg.env)

def env_rate():
    env.reset()
    start = time.perf_counter()
    for _ in range(2000):
        _, _, terminated, truncated, _ = env.step(np.zeros(2))
        if terminated or truncated:
            env.reset()
    return 2000 / (time.perf_counter() - start)

def train_rate():
    learner = make_learner(cfg, env)
    steps, start = 0, time.perf_counter()
    for trial in range(6):
        behaviour, random = schedule(trial)
        steps += run_episode(env, learner, behaviour, "learn", random=random).steps
    return steps / (time.perf_counter() - start)

print(json.dumps({"env": statistics.median(env_rate() for _ in range(7)), "train": statistics.median(train_rate() for _ in range(5))}))
"""


def measure(tree: Path, recipe: str) -> dict:
    out = subprocess.run([sys.executable, "-c", MEASURE, str(tree), recipe], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(rounds: int = 3) -> int:
    with tempfile.TemporaryDirectory() as scratch:
        trees = [Path(scratch) / commit for commit, _ in STEPS]
        try:
            for (commit, _), tree in zip(STEPS, trees):
                subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(tree), commit], check=True)
            runs = [[(measure(tree, "paper"), measure(tree, "aligned")) for tree in trees] for _ in range(rounds)]
        finally:
            for tree in trees:
                if tree.exists():
                    subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], check=True)
    rows = []
    for i, (commit, what) in enumerate(STEPS):
        median = [{key: statistics.median(r[i][k][key] for r in runs) for key in ("env", "train")} for k in (0, 1)]
        rows.append((commit, what, *median))
    base = rows[0]
    print("| step (commit) | paper: env steps/s | paper: train steps/s | aligned: env | aligned: train |")
    print("|---|---|---|---|---|")
    for commit, what, paper, aligned in rows:
        cells = [
            f"{rate[key]:,.0f} ({rate[key] / ref[key]:.2f}x)"
            for rate, ref in ((paper, base[2]), (aligned, base[3]))
            for key in ("env", "train")
        ]
        print(f"| {what} ({commit}) | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(int(sys.argv[1]) if len(sys.argv) > 1 else 3))
