"""Greedy rollouts: the behaviours, the controllers alone, and the torques the Q-nets chose."""

import numpy as np
import pytest

from pmrobot.env.controller import PotentialFieldConfig
from pmrobot.env.world_env import WorldEnv


def test_evaluation_adds_the_safe_behaviours_own_controller_alone(paper_path):
    import dataclasses

    from pmrobot.experiments.evaluation.run import episode_metrics, orderings
    from pmrobot.learn.build import make_learner
    from pmrobot.learn.config import TrainConfig
    from pmrobot.learn.rollouts import evaluate_greedy
    from pmrobot.world.worldfile import load_world

    base = TrainConfig()
    for behaviour_fields, labels in ((True, ["energy", "hasty", "safe", "potential_field", "potential_field_safe"]),
                                     (False, ["energy", "hasty", "safe", "potential_field"])):
        controller = PotentialFieldConfig(kind="navigation", behaviour_fields=behaviour_fields)
        cfg = dataclasses.replace(base, trials=1, env=dataclasses.replace(base.env, controller=controller))
        env = WorldEnv(load_world(paper_path), cfg.env)
        episodes = evaluate_greedy(env, make_learner(cfg, env))
        assert [ep.behaviour for ep in episodes] == labels
        b = {ep.behaviour: episode_metrics(ep) for ep in episodes}
        claims = orderings(b)
        if behaviour_fields:
            assert b["potential_field_safe"]["min_danger_distance_m"] > 1.0 > b["potential_field"]["min_danger_distance_m"]
        else:  # one controller: its own is the one
            assert claims["safe_beats_its_controller"] == claims["safe_beats_controller"]


def test_greedy_episodes_count_the_q_nets_most_common_torques(paper_path):
    """top_action_share: the share of a greedy episode's steps at its most common u_q, as the recorded
    torques (u - u_c) show it; the controller alone has none, and the evaluate table shows '-'."""
    import collections
    import dataclasses

    from pmrobot.experiments.campaigns.runstats import format_comparison
    from pmrobot.experiments.evaluation.run import episode_metrics
    from pmrobot.learn.build import make_learner
    from pmrobot.learn.config import TrainConfig
    from pmrobot.learn.rollouts import evaluate_greedy
    from pmrobot.world.worldfile import load_world

    base = TrainConfig()
    cfg = dataclasses.replace(base, trials=1, env=dataclasses.replace(base.env, controller=PotentialFieldConfig(kind="navigation")))
    env = WorldEnv(load_world(paper_path), cfg.env)
    episodes = evaluate_greedy(env, make_learner(cfg, env), record=True)
    for ep in episodes:
        t = ep.trajectory
        if ep.behaviour == "potential_field":
            assert ep.top_action_share is None and "top_action_share" not in episode_metrics(ep)
            continue
        pairs = collections.Counter(zip(np.round(t["u_r"] - t["u_cr"], 9), np.round(t["u_l"] - t["u_cl"], 9)))
        assert ep.top_action_share == pytest.approx(max(pairs.values()) / ep.steps)
        assert 0 < ep.top_action_share <= 1
    result = {"seed": 0, "behaviours": {ep.behaviour: episode_metrics(ep) for ep in episodes}, "orderings": {}, "trials_to_threshold": dict.fromkeys(("energy", "hasty", "safe")), "thresholds": dict.fromkeys(("energy", "hasty", "safe"), 0.0)}
    table = format_comparison({"paper": [result]})
    assert "| potential_field |" in table and table.split("| potential_field |")[1].split("\n")[0].rstrip().endswith("| - |")
