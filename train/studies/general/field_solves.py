"""What the fields of a training set cost: every world's environment built (its cost-to-go fields
solved) as a run across the set builds them at each world's first trial, timed, with the process's
resident memory before and after.

    python train/studies/general/field_solves.py runs/general/maps-2000 --config train/general.yaml
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from pmrobot.env.world_set_env import WorldSetEnv
from pmrobot.learn.config import load_config
from pmrobot.world.worldfile import load_world
from pmrobot.world.worldset import world_set_paths


def resident_mib() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("worlds", nargs="+")
    p.add_argument("--config", required=True)
    args = p.parse_args()
    cfg = load_config(args.config)
    worlds = [load_world(path) for path in world_set_paths(args.worlds)]
    before = resident_mib()
    began = time.perf_counter()
    env = WorldSetEnv(worlds, cfg.env)
    for i in range(len(worlds)):
        env.world_env(i)
    took = time.perf_counter() - began
    after = resident_mib()
    print(f"{len(worlds)} worlds at env.field_resolution_m = {cfg.env.field_resolution_m:g} m: fields solved in {took:.1f} s "
          f"({took / len(worlds):.2f} s a world); resident memory {before:.0f} -> {after:.0f} MiB (+{(after - before) / len(worlds):.1f} MiB a world)")


if __name__ == "__main__":
    main()
