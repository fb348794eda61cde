"""Does the reference optimum lie inside the learned recipe's action space? Each objective's optimum
torques (a `pmrobot optimum` file) replayed through the controller: at each step the Q-net torque
the plan needs, u - u_c, against the box |u_q| <= bound; the steps that need more than the box, and
what the replay becomes when the box clips them.

    python train/studies/online-learner/optimum_in_box.py WORLD CONFIG OPTIMUM.json
"""

import json
import sys

import numpy as np

from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import load_config
from pmrobot.world.worldfile import load_world


def main(world_path: str, config_path: str, optimum_path: str) -> None:
    world, cfg, optimum = load_world(world_path), load_config(config_path), json.loads(open(optimum_path).read())
    env = WorldEnv(world, cfg.env)
    bound = cfg.env.qnet_torque_bound
    for objective in ("energy", "hasty", "safe"):
        if objective not in optimum:
            continue
        torques = np.array(optimum[objective]["torques"])
        env.reset(seed=0)
        outside, energy, k, done = 0, 0.0, 0, False
        while not done and k < len(torques):
            need = torques[k] - np.array(env.controller_torques())
            outside += int(np.abs(need).max() > bound + 1e-9)
            _, _, terminated, truncated, info = env.step(np.clip(need, -bound, bound))
            energy += info["energy"]
            k, done = k + 1, terminated or truncated
        print(f"{world.name} {objective:6s}: {outside} of {len(torques)} steps need |u - u_c| > {bound:g}; the optimum {optimum[objective]['time_s']:.1f} s, "
              f"{optimum[objective]['energy']:.4g}; through the box {info['time_s']:.1f} s, {energy:.4g}, {'arrives' if terminated else 'not there by the last planned step'}")


if __name__ == "__main__":
    main(*sys.argv[1:4])
