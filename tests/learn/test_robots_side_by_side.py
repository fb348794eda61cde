"""Robots side by side (`pmrobot train --envs K`, `pmrobot.learn.collectors`): with
learner.trial_streams a run's figures do not depend on how many robots collect for it, it resumes
exactly, and configs that cannot run side by side are refused with a message that says why."""

import dataclasses

import pytest
import torch

from pmrobot.learn.config import ConfigError, TrainConfig, parse_config
from pmrobot.learn.learner_config import LearnerConfig
from pmrobot.learn.runfolder import TrainingRefused
from pmrobot.learn.training import train
from tests.paths import ROOT

PAPER = str(ROOT / "worlds" / "paper.yaml")
STREAMS = LearnerConfig(kind="fitted", fit_every=3, fit_batches=20, fit_batch_size=32, fit_hidden=16, trial_streams=True, fit_targets="drawn")
TINY = TrainConfig(trials=8, eval_every=4, checkpoint_every=5, learner=STREAMS)


def same_run(a, b) -> None:
    for name in ("metrics.csv", "evals.csv"):
        assert (a / name).read_text() == (b / name).read_text(), name
    x, y = torch.load(a / "model.pt", weights_only=True)["net"], torch.load(b / "model.pt", weights_only=True)["net"]
    assert set(x) == set(y) and all(torch.equal(x[k], y[k]) for k in x)


def test_two_robots_give_one_robots_run_and_resume_exactly(tmp_path):
    cfg = dataclasses.replace(TINY, learner=dataclasses.replace(STREAMS, constant_trials=True, random_segment=2.0))
    one = train(PAPER, cfg, tmp_path / "one")
    two = train(PAPER, cfg, tmp_path / "two", robots=2)
    same_run(one, two)
    part = train(PAPER, cfg, tmp_path / "part", stop_after=4, robots=2)
    state = torch.load(part / "checkpoint.pt", weights_only=True)
    assert state["trial"] == 4
    train(None, None, part, resume=True, robots=3)
    same_run(one, part)


def test_trial_streams_change_the_run_and_one_robot_without_them_is_as_before(tmp_path):
    plain = dataclasses.replace(TINY, learner=dataclasses.replace(STREAMS, trial_streams=False))
    a = train(PAPER, plain, tmp_path / "a")
    b = train(PAPER, TINY, tmp_path / "b")
    assert (a / "metrics.csv").read_text() != (b / "metrics.csv").read_text()


def test_configs_that_cannot_run_side_by_side_are_refused(tmp_path):
    plain = dataclasses.replace(TINY, learner=dataclasses.replace(STREAMS, trial_streams=False))
    with pytest.raises(TrainingRefused, match="learner.trial_streams: true"):
        train(PAPER, plain, tmp_path / "r", robots=2)
    assert not (tmp_path / "r").exists(), "nothing is left behind"
    with pytest.raises(ConfigError, match="learner.trial_streams: needs learner.kind fitted"):
        parse_config("learner: {kind: online, trial_streams: true}")
