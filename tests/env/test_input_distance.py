"""env.input_distance_m: inputs scaled the same on every map (for training across maps), the default unchanged."""

import dataclasses

import numpy as np
import pytest

from pmrobot.env.settings import EnvConfig
from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import ConfigError, parse_config
from pmrobot.world.worldfile import load_world

SLIPPERY2_DISTANCE = 6  # the observation's index of the second slippery region's distance


def test_the_scaling_is_the_same_on_every_map_and_an_absent_region_reads_as_that_distance():
    fixed = EnvConfig(input_distance_m=12.0, danger_inputs=True, position_inputs=False, range_beams=4)
    paper, gap = WorldEnv(load_world("paper"), fixed), WorldEnv(load_world("gap"), fixed)  # 10 x 10 m and 16 x 8 m
    assert np.array_equal(paper.input_offset, gap.input_offset) and np.array_equal(paper.input_scale, gap.input_scale)
    obs, _ = gap.reset()
    assert len(load_world("gap").of_kind("slippery")) == 1 and obs[SLIPPERY2_DISTANCE] == pytest.approx(12.0)
    assert gap.observation_space.contains(obs)
    plain = WorldEnv(load_world("gap"), dataclasses.replace(fixed, input_distance_m=0.0))
    obs, _ = plain.reset()
    assert obs[SLIPPERY2_DISTANCE] == pytest.approx(np.hypot(16, 8)), "the default: a diagonal away"
    assert not np.array_equal(plain.input_scale, WorldEnv(load_world("paper"), dataclasses.replace(fixed, input_distance_m=0.0)).input_scale)


def test_the_setting_is_range_checked():
    with pytest.raises(ConfigError, match="env.input_distance_m: must be 0"):
        parse_config("env: {input_distance_m: -1}")
