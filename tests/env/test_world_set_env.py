"""`WorldSetEnv`: several worlds behind one environment. A reset names its world (or draws one);
worlds whose learner inputs would be scaled differently, and sets whose fields would not fit in
memory together, are refused before anything is solved; it pickles without its worlds' state."""

import dataclasses
import pickle

import numpy as np
import pytest

from pmrobot.env import settings
from pmrobot.env.fields import FieldsTooLarge
from pmrobot.env.settings import EnvConfig
from pmrobot.env.world_env import WorldEnv
from pmrobot.env.world_set_env import InputsDiffer, WorldSetEnv
from pmrobot.world.worldfile import load_world

GENERAL = EnvConfig(position_inputs=False, input_distance_m=10.0)


def test_a_reset_runs_the_world_it_names_as_that_worlds_own_environment():
    worlds = [load_world("paper"), load_world("gap")]
    env = WorldSetEnv(worlds, GENERAL)
    for index, world in enumerate(worlds):
        obs, info = env.reset(options={"world": index})
        alone, _ = WorldEnv(world, GENERAL).reset()
        assert info["world"] == index and env.world.name == world.name
        np.testing.assert_array_equal(obs, alone)
        assert env.observation_space.contains(obs)
        step = env.step(np.zeros(2))[0]
        assert env.observation_space.shape == step.shape
    env.reset(seed=3)
    drawn = {env.reset()[1]["world"] for _ in range(20)}
    assert drawn == {0, 1}, "without 'world' a reset draws one from np_random"
    with pytest.raises(ValueError, match="0 to 1"):
        env.reset(options={"world": 2})
    copy = pickle.loads(pickle.dumps(env))
    np.testing.assert_array_equal(copy.reset(options={"world": 1})[0], env.reset(options={"world": 1})[0])


def test_worlds_scaled_differently_and_fields_too_large_together_are_refused(monkeypatch):
    worlds = [load_world("paper"), load_world("gap")]
    with pytest.raises(InputsDiffer, match="env.position_inputs: false"):
        WorldSetEnv(worlds, EnvConfig())
    with pytest.raises(InputsDiffer, match="env.input_distance_m"):
        WorldSetEnv(worlds, dataclasses.replace(GENERAL, input_distance_m=0.0))
    monkeypatch.setattr(settings, "FIELD_CACHE_BYTES", settings.field_bytes(10_000))
    with pytest.raises(FieldsTooLarge, match="the 2 worlds' cost-to-go fields would take"):
        WorldSetEnv(worlds, GENERAL)
