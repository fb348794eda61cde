"""The energy objective's reward per step at a steady pace, in the learned recipe with the standby draw:
a 37 m straight with no regions, both wheels at the controller's 0.012 plus one constant Q-net
torque, the reward averaged over steps 80-150 (the pace settled). The differences between paces are
what the energy net has to learn.

    python train/studies/online-learner/energy_reward_per_step.py [CONFIG]
"""

import dataclasses
import sys

import numpy as np

from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import load_config
from pmrobot.world.worldfile import load_world_text

STRAIGHT = """
name: straight
bounds: [[0, 0], [40, 4]]
start: {position: [1, 2], heading_deg: 0}
target: {position: [38, 2], radius: 0.3}
regions: []
"""


def main(config_path: str) -> None:
    cfg = dataclasses.replace(load_config(config_path).env, time_limit_s=200.0)
    bound = cfg.qnet_torque_bound
    for u_q in np.linspace(-bound, bound, 5):
        env = WorldEnv(load_world_text(STRAIGHT), cfg)
        env.reset(seed=0)
        rewards = [env.step(np.array([u_q, u_q]))[1][0] for _ in range(150)]
        speed = float(np.hypot(*env._readout.velocity))
        print(f"u = {cfg.controller.forward_torque + u_q:.3f} per wheel, {speed:.2f} m/s: energy reward {np.mean(rewards[80:]):+.3f} a step")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "train/results/learned-design/standby-30.yaml")
