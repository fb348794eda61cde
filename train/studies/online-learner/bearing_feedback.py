"""No learning, in the Q-net's own action box: steer toward one of the field bearings the Q-net sees.

u_q = clip([f + k b, f - k b], -bound, bound) on [right, left], with b the bearing (relative to the
heading) of the terrain field's or the safe field's steepest descent (the observations the learned
recipe adds), over a small grid of forward offsets f and gains k. It prints every policy's figures,
then the best per objective (arriving without a contact): a hand-set feedback that needs no
learning, to set beside the best constant torques and the learned behaviours.

    python train/studies/online-learner/bearing_feedback.py WORLD CONFIG
"""

import sys

import numpy as np

from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import load_config
from pmrobot.world.worldfile import load_world


def run(env: WorldEnv, bound: float, index: int, forward: float, gain: float) -> dict:
    obs, _ = env.reset(seed=0)
    energy, danger_time, nearest, done = 0.0, 0.0, np.inf, False
    while not done:
        turn = gain * float(obs[index])
        obs, _, terminated, truncated, info = env.step(np.clip([forward + turn, forward - turn], -bound, bound))
        energy += info["energy"]
        nearest = min(nearest, info["danger_distance"])
        danger_time += env.config.dt * (info["danger_distance"] <= 0)
        done = terminated or truncated
    return {"time_s": info["time_s"], "energy": energy, "danger_time_s": danger_time, "min_danger_distance_m": nearest, "contacts": info["collisions"], "reached": bool(terminated)}


def main(world_path: str, config_path: str) -> None:
    world, cfg = load_world(world_path), load_config(config_path)
    env = WorldEnv(world, cfg.env)
    bound = cfg.env.qnet_torque_bound
    first = env.observation_space.shape[0] - 2  # the field bearings are the last two inputs
    rows = []
    for index, field in ((first, "terrain"), (first + 1, "safe")):
        for forward in np.linspace(-bound / 2, bound, 4):
            for gain in (0.005, 0.01, 0.02, 0.04):
                m = run(env, bound, index, float(forward), gain)
                rows.append((field, float(forward), gain, m))
                print(f"{field:8s} f {forward:+.4f} k {gain:.3f}: time {m['time_s']:5.1f} s  energy {m['energy']:9.4g}  danger {m['danger_time_s']:4.1f} s  "
                      f"min d {m['min_danger_distance_m']:5.2f} m  contacts {m['contacts']}  {'arrives' if m['reached'] else 'does not arrive'}")
    clean = [r for r in rows if r[3]["reached"] and r[3]["contacts"] == 0]
    for objective, key in (("energy", lambda m: m["energy"]), ("hasty", lambda m: m["time_s"]), ("safe", lambda m: (m["danger_time_s"], -m["min_danger_distance_m"]))):
        field, forward, gain, m = min(clean, key=lambda r: key(r[3]))
        print(f"best {objective}: {field} bearing, f {forward:+.4f}, k {gain:.3f}: time {m['time_s']:.1f} s, energy {m['energy']:.4g}, "
              f"danger {m['danger_time_s']:.1f} s, min distance {m['min_danger_distance_m']:.2f} m")


if __name__ == "__main__":
    main(*sys.argv[1:3])
