"""Training across worlds (`pmrobot train A B ...`): each trial runs the world (seed, trial) draws,
the run folder keeps every world, resume and robots side by side give the same run, and evaluation
on a set of worlds reads one row per world against its own baselines."""

import dataclasses
import json

import pytest

from pmrobot.env.settings import EnvConfig
from pmrobot.env.world_set_env import InputsDiffer
from pmrobot.experiments.evaluation.worlds import evaluate_worlds, format_worlds
from pmrobot.learn.config import TrainConfig
from pmrobot.learn.training import train, training_world
from tests.learn.test_robots_side_by_side import STREAMS, same_run
from tests.paths import ROOT

WORLDS = [str(ROOT / "worlds" / f"{name}.yaml") for name in ("paper", "gap", "crossing")]
ACROSS = TrainConfig(trials=9, eval_every=3, checkpoint_every=4, learner=STREAMS,
                     env=EnvConfig(position_inputs=False, input_distance_m=10.0, field_resolution_m=0.1))


def test_a_run_across_worlds_keeps_them_and_resumes_and_shares_out_exactly(tmp_path):
    one = train(WORLDS, ACROSS, tmp_path / "one")
    kept = sorted(p.name for p in (one / "worlds").iterdir())
    assert kept == ["0000-paper.yaml", "0001-gap.yaml", "0002-crossing.yaml"]
    assert (one / "world.yaml").read_text() == (ROOT / "worlds" / "paper.yaml").read_text()
    metrics = (one / "metrics.csv").read_text().splitlines()[1:]
    drawn = [training_world(3, ACROSS.seed, t) for t in range(ACROSS.trials)]
    assert len(set(drawn)) == 3, "the nine trials visit every world"
    lengths = {w: {row.split(",")[3] for row, d in zip(metrics, drawn) if d == w} for w in range(3)}
    assert all(lengths.values()) and lengths[0] != lengths[1]
    part = train(WORLDS, ACROSS, tmp_path / "part", stop_after=4)
    train(None, None, part, resume=True)
    same_run(one, part)
    two = train(WORLDS, ACROSS, tmp_path / "two", robots=2)
    same_run(one, two)

    result = evaluate_worlds(one, [WORLDS[0], str(ROOT / "worlds" / "narrow.yaml")], figures=True)
    rows = {e["world"]: e for e in result["worlds"]}
    assert rows["paper"]["trained_on"] and not rows["narrow"]["trained_on"]
    assert result["summary"]["all_arrive"]["of"] == 1, "the summary is over the unseen worlds only"
    assert rows["paper"]["optimum"] is not None, "a shipped optimum judges its world"
    for entry in result["worlds"]:
        assert {"energy", "hasty", "safe", "potential_field", "constant_energy", "constant_hasty", "constant_safe"} <= set(entry["rows"])
    assert json.loads((one / "evaluation-worlds-worlds.json").read_text())["worlds"][1]["world"] == "narrow"
    assert (one / "worlds-worlds.png").stat().st_size > 10_000
    text = format_worlds(result)
    assert "narrow" in text and "paper *" in text and "unseen worlds: 1" in text


def test_worlds_whose_inputs_differ_are_refused_before_anything_is_written(tmp_path):
    plain = dataclasses.replace(ACROSS, env=EnvConfig())
    with pytest.raises(InputsDiffer, match="position_inputs: false"):
        train(WORLDS, plain, tmp_path / "r")
    assert not (tmp_path / "r").exists()
