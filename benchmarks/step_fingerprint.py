"""A fingerprint of the environment step's outputs over recorded episodes: every shipped world, the
learned recipe's environment with and without 16 range beams, seeded random torques within the
Q-net's bound, whole episodes. Hashes each step's observation, reward vector, terminated, truncated
and info (every key, values in repr). Two versions of the step are the same bit for bit when they
print the same fingerprint:

    python benchmarks/step_fingerprint.py [--episodes N]
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
from pathlib import Path

import numpy as np

from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import load_config
from pmrobot.world.worldfile import shipped_worlds

ROOT = Path(__file__).resolve().parents[1]


def fingerprint(episodes: int) -> tuple[str, int]:
    base = load_config(ROOT / "train" / "learned.yaml").env
    digest, steps = hashlib.sha256(), 0
    for beams in (0, 16):
        cfg = dataclasses.replace(base, range_beams=beams)
        for name in sorted(shipped_worlds()):
            env = WorldEnv(name, config=cfg)
            rng = np.random.default_rng(0)
            bound = cfg.qnet_torque_bound
            for episode in range(episodes):
                obs, info = env.reset(seed=episode)
                digest.update(obs.tobytes() + repr(sorted(info.items())).encode())
                done = False
                while not done:
                    obs, reward, terminated, truncated, info = env.step(rng.uniform(-bound, bound, 2))
                    digest.update(obs.tobytes() + np.asarray(reward).tobytes() + bytes([terminated, truncated]) + repr(sorted(info.items())).encode())
                    done = terminated or truncated
                    steps += 1
    return digest.hexdigest()[:16], steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=2)
    args = parser.parse_args()
    digest, steps = fingerprint(args.episodes)
    print(f"{digest} over {steps} steps")


if __name__ == "__main__":
    main()
