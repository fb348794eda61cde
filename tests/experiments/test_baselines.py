"""The best no-learning policy per behaviour: constant torque pairs on each behaviour's controller,
checked against rollouts written out by hand, and the claim that learning beats it, which must fail
for a Q-net that drives a constant."""

import numpy as np
import pytest

from pmrobot.env.world_env import WorldEnv
from pmrobot.experiments.evaluation.baselines import best_constants
from pmrobot.experiments.evaluation.claims import PREFIX, beats, own_score
from pmrobot.experiments.evaluation.run import episode_metrics, evaluate_run
from pmrobot.learn.config import TrainConfig, load_config
from pmrobot.learn.training import train
from tests.paths import config_file


def by_hand(env: WorldEnv, behaviour: str, u_q) -> dict:
    """One rollout of a constant pair, the loop written out: the behaviour's controller plus u_q."""
    env.reset()
    energy, steps, danger_steps, nearest = 0.0, 0, 0, np.inf
    while True:
        env.driving = behaviour
        _, _, terminated, truncated, info = env.step(np.asarray(u_q, dtype=float))
        energy += info["energy"]
        steps += 1
        danger_steps += info["danger_distance"] == 0.0
        nearest = min(nearest, info["danger_distance"])
        if terminated or truncated:
            return {"reached": terminated, "energy": energy, "time_s": steps * env.config.dt, "min_danger_distance_m": nearest}


@pytest.mark.parametrize("recipe", ["paper", "aligned"])
def test_each_best_constant_is_the_best_of_the_grid_by_hand(recipe):
    cfg = load_config(config_file(recipe))
    env = WorldEnv("paper", cfg.env)
    best = best_constants(env, cfg.env.qnet_torque_bound, 3, episode_metrics)  # a 3 x 3 grid: 9 pairs a controller
    levels = (-cfg.env.qnet_torque_bound, 0.0, cfg.env.qnet_torque_bound)
    for behaviour, chosen in best.items():
        hand = {(a, b): by_hand(env, behaviour, (a, b)) for a in levels for b in levels}
        mine = hand[tuple(chosen["u_q"])]
        assert mine["reached"] == chosen["reached"]
        assert mine["energy"] == pytest.approx(chosen["energy"], abs=1e-6)  # metrics are rounded to 6 digits
        assert mine["time_s"] == pytest.approx(chosen["time_s"])
        assert mine["min_danger_distance_m"] == pytest.approx(chosen["min_danger_distance_m"], abs=1e-6)
        arrived = [m for m in hand.values() if m["reached"]]
        if behaviour == "energy":
            assert chosen["energy"] == pytest.approx(min(m["energy"] for m in arrived), abs=1e-6)
        if behaviour == "hasty":
            assert chosen["time_s"] == pytest.approx(min(m["time_s"] for m in arrived))


def test_ranking_prefers_arriving_then_no_collision_then_the_objective():
    base = {"reached": True, "collisions": 0, "energy": 0.3, "time_s": 10.0, "danger_time_s": 0.0, "min_danger_distance_m": 1.0}
    assert own_score("energy", base) < own_score("energy", {**base, "reached": False, "energy": 0.1})
    assert own_score("hasty", base) < own_score("hasty", {**base, "collisions": 1, "time_s": 5.0})
    assert own_score("safe", {**base, "min_danger_distance_m": 2.0}) < own_score("safe", base)
    assert not beats("energy", base, base) and beats("energy", {**base, "energy": 0.29}, base)


def test_a_q_net_that_drives_a_constant_does_not_beat_the_best_constant(tmp_path):
    """Zero the Q-nets' action weights: every state's argmax is then the grid's first pair, held
    throughout, which the baseline search rolls out too, so no behaviour can beat it."""
    import torch

    from pmrobot.learn.runfolder import load_model, save_model

    run = train("paper", TrainConfig(trials=3, eval_every=0), tmp_path / "run")
    net = load_model(run / "model.pt")
    net["w1a"] = torch.zeros_like(net["w1a"])
    save_model(run / "model.pt", net)
    result = evaluate_run(run, figures=False)
    b = result["behaviours"]
    for behaviour in ("energy", "hasty", "safe"):
        assert b[behaviour]["top_action_share"] == 1.0  # one pair throughout
        assert result["orderings"][f"{behaviour}_beats_best_constant_at_all"] is False
        assert result["orderings"][f"{behaviour}_beats_best_constant_by_margin"] is False
        assert own_score(behaviour, b[PREFIX + behaviour]) <= own_score(behaviour, b[behaviour])
    margins = result["learning_margins"]
    assert margins["energy_over_constant_pct"] <= 1e-9 and margins["hasty_over_constant_s"] <= 1e-9


def test_the_margin_test_and_the_bars_rule():
    """by margin: energy 2 %, time 5 %, safe 0.5 m or 0.5 s; the bar's rule (its own flag) counts a
    behaviour that beats its constant by that margin or is within that margin of the optimum, whatever
    the constant's own gap to the optimum, and says which half held."""
    from pmrobot.experiments.evaluation.claims import RULE, bar_halves, learning_claims, room_closed

    def m(energy=1.0, time_s=10.0, danger=0.0, distance=1.0, reached=True, collisions=0):
        return {"energy": energy, "time_s": time_s, "danger_time_s": danger, "min_danger_distance_m": distance, "reached": reached, "collisions": collisions}

    constant = {PREFIX + "energy": m(energy=1.0), PREFIX + "hasty": m(time_s=10.0), PREFIX + "safe": m(distance=1.0)}
    just = {"energy": m(energy=0.979), "hasty": m(time_s=9.49), "safe": m(distance=1.51), **constant}
    short = {"energy": m(energy=0.99), "hasty": m(time_s=9.6), "safe": m(distance=1.4), **constant}
    claims = learning_claims(just)
    assert all(claims[f"{b}_beats_best_constant_by_margin"] and claims[f"{b}_{RULE}"] for b in ("energy", "hasty", "safe"))
    assert not any(k.endswith("_within_margin_of_optimum") for k in claims), "no optimum, no such flag"
    claims = learning_claims(short)
    assert all(claims[f"{b}_beats_best_constant_at_all"] and not claims[f"{b}_beats_best_constant_by_margin"] for b in ("energy", "hasty", "safe"))
    assert learning_claims({**short, "safe": m(distance=0.2, danger=0.0), PREFIX + "safe": m(distance=0.0, danger=1.0)})["safe_beats_best_constant_by_margin"]
    assert not learning_claims({**just, "energy": m(energy=0.5, collisions=1)})["energy_beats_best_constant_by_margin"]
    # The optimum's energy 0.975: the constant is 2.6 % above it (not within the margin), the learned
    # 0.99 is 1.5 % above it: it counts by the second half, and "beats ... by margin" stays false.
    optimum = {"energy": m(energy=0.975), "hasty": m(time_s=5.0), "safe": m(distance=3.0)}
    near = learning_claims(short, optimum)
    assert near["energy_within_margin_of_optimum"] and near[f"energy_{RULE}"] and not near["energy_beats_best_constant_by_margin"]
    assert not near[f"hasty_{RULE}"] and not near["hasty_within_margin_of_optimum"]
    assert bar_halves(near) == {"energy": "near the optimum", "hasty": "neither", "safe": "neither"}
    assert bar_halves(learning_claims(just, {"energy": m(energy=0.97)}))["energy"] == "both"
    assert not learning_claims({**short, "energy": m(energy=1.02)}, optimum)[f"energy_{RULE}"]
    # The share of the room closed: the constant 0, the optimum 1.
    closed = room_closed(short, optimum)
    assert closed == pytest.approx({"energy": 0.01 / 0.025, "hasty": 0.4 / 5.0, "safe": 0.4 / 2.0}, abs=1e-4)
    assert room_closed(short, {"energy": m(energy=1.0)})["energy"] is None, "no room: the constant is the optimum"
    through = {**short, "safe": m(distance=0.0, danger=2.0), PREFIX + "safe": m(distance=0.0, danger=4.0)}
    assert room_closed(through, {"safe": m(distance=0.0, danger=1.0)})["safe"] == pytest.approx(2.0 / 3.0, abs=1e-4), "every route crosses danger: the time in it"
