"""A learner built for a config: its inputs and its cross-criticism masks over the controllers."""

import numpy as np

from pmrobot.env.controller import PotentialFieldConfig
from pmrobot.env.world_env import WorldEnv


def test_cross_criticism_joins_only_behaviours_on_one_controller(paper_path):
    import dataclasses

    from pmrobot.learn.build import make_learner
    from pmrobot.learn.config import TrainConfig
    from pmrobot.world.worldfile import load_world

    world = load_world(paper_path)
    for kind, behaviour_fields, cross, expected in (
        ("navigation", True, True, [[1, 1, 0], [1, 1, 0], [0, 0, 1]]),
        ("navigation", False, True, np.ones((3, 3))),
        ("khatib", True, True, np.ones((3, 3))),  # one controller whatever drives
        ("navigation", True, False, np.eye(3)),
    ):
        base = TrainConfig()
        cfg = dataclasses.replace(
            base,
            env=dataclasses.replace(base.env, controller=PotentialFieldConfig(kind=kind, behaviour_fields=behaviour_fields)),
            learner=dataclasses.replace(base.learner, cross_criticism=cross),
        )
        np.testing.assert_array_equal(make_learner(cfg, WorldEnv(world, cfg.env)).masks, expected)
