"""How much is there to learn in the learned recipe's own action space? A search, not a learner: the
cross-entropy method over open-loop sequences of the Q-net's torques u_q (held for `hold` steps each,
inside the box), driven through the same controller in the environment, started from the best
constant pair. The best sequence found for each objective, arriving without a contact, beside the
best constant: a lower bound on what any policy in this box can reach from the world's start.

    python train/studies/online-learner/box_search.py WORLD CONFIG [OBJECTIVE ...]
"""

import sys

import numpy as np

from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import load_config
from pmrobot.physics.torques import torque_grid
from pmrobot.world.worldfile import load_world

HOLD, POPULATION, ELITES, ITERATIONS = 5, 60, 10, 60


def rollout(env: WorldEnv, sequence: np.ndarray) -> dict:
    env.reset(seed=0)
    energy, danger_time, nearest, k, done = 0.0, 0.0, np.inf, 0, False
    while not done:
        _, _, terminated, truncated, info = env.step(sequence[min(k // HOLD, len(sequence) - 1)])
        energy += info["energy"]
        nearest = min(nearest, info["danger_distance"])
        danger_time += env.config.dt * (info["danger_distance"] <= 0)
        k, done = k + 1, terminated or truncated
    return {"time_s": info["time_s"], "energy": energy, "danger_time_s": danger_time, "min_danger_distance_m": nearest, "contacts": info["collisions"],
            "reached": bool(terminated), "target_distance_m": info.get("target_distance", 0.0)}


def score(objective: str, m: dict) -> tuple:
    own = {"energy": (m["energy"],), "hasty": (m["time_s"],), "safe": (m["danger_time_s"], -m["min_danger_distance_m"])}[objective]
    return (not m["reached"] or m["contacts"] > 0, *own)


def search(env: WorldEnv, objective: str, steps: int, bound: float, start: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, dict]:
    segments = -(-steps // HOLD)
    mean, sigma = np.tile(start, (segments, 1)), np.full((segments, 2), bound / 2)
    best = (start[None, :].repeat(segments, 0), rollout(env, start[None, :]))
    for _ in range(ITERATIONS):
        samples = np.clip(mean + sigma * rng.standard_normal((POPULATION, segments, 2)), -bound, bound)
        results = [(s, rollout(env, s)) for s in samples]
        results.sort(key=lambda r: score(objective, r[1]))
        if score(objective, results[0][1]) < score(objective, best[1]):
            best = results[0]
        elite = np.stack([s for s, _ in results[:ELITES]])
        mean, sigma = elite.mean(0), np.maximum(elite.std(0), bound / 50)
    return best


def main(world_path: str, config_path: str, objectives: list[str]) -> None:
    world, cfg = load_world(world_path), load_config(config_path)
    env = WorldEnv(world, cfg.env)
    bound = cfg.env.qnet_torque_bound
    constants = torque_grid(bound, cfg.learner.grid_size)
    rng = np.random.default_rng(0)
    for objective in objectives or ["energy", "hasty", "safe"]:
        ranked = sorted(((score(objective, m), c, m) for c in constants for m in [rollout(env, c[None, :])]), key=lambda r: r[0])
        _, constant, m = ranked[0]
        steps = int(round(m["time_s"] / cfg.env.dt)) * (2 if objective != "hasty" else 1)
        _, found = search(env, objective, steps, bound, constant, rng)
        for label, f in (("best constant", m), ("best sequence found", found)):
            print(f"{world.name} {objective:6s} {label:20s}: time {f['time_s']:5.1f} s  energy {f['energy']:9.4g}  danger {f['danger_time_s']:4.1f} s  "
                  f"min d {f['min_danger_distance_m']:5.2f} m  contacts {f['contacts']}  {'arrives' if f['reached'] else 'does not arrive'}")
        sys.stdout.flush()


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3:])
