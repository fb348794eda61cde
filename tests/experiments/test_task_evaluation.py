"""Training across tasks and evaluating on held-out ones: a task per trial, deterministic and resumable,
and the held-out read-out against each pair's own best constant."""

import dataclasses
import json

import numpy as np

from pmrobot.env.tasks import task_set
from pmrobot.experiments.evaluation.run import evaluate_run, format_evaluation
from pmrobot.learn.config import TrainConfig
from pmrobot.learn.runfolder import read_csv
from pmrobot.learn.training import train, training_task
from pmrobot.world.worldfile import load_world
from tests.paths import ROOT

PAPER = ROOT / "worlds" / "paper.yaml"
TASKS = TrainConfig(trials=6, eval_every=3, checkpoint_every=2)
TASKS = dataclasses.replace(TASKS, env=dataclasses.replace(TASKS.env, tasks=True))


def test_training_draws_a_task_per_trial_deterministically_and_resumes_exactly(tmp_path):
    tasks = task_set(load_world(PAPER))
    drawn = [training_task(tasks, 0, t) for t in range(6)]
    assert len({json.dumps(d) for d in drawn}) == 6 and drawn == [training_task(tasks, 0, t) for t in range(6)]
    whole = train(PAPER, TASKS, tmp_path / "whole")
    plain = train(PAPER, dataclasses.replace(TASKS, env=dataclasses.replace(TASKS.env, tasks=False)), tmp_path / "plain")
    assert (whole / "metrics.csv").read_text() != (plain / "metrics.csv").read_text()
    # The learning curves stay on the world's own task: the same greedy start as the single-task run.
    assert read_csv(whole / "evals.csv")[0] == read_csv(plain / "evals.csv")[0]
    part = train(PAPER, TASKS, tmp_path / "part", stop_after=3)
    train(None, None, part, resume=True)
    assert (whole / "metrics.csv").read_text() == (part / "metrics.csv").read_text()


def test_evaluate_runs_held_out_pairs_against_their_own_best_constants(tmp_path):
    run = train(PAPER, dataclasses.replace(TASKS, trials=3), tmp_path / "run")
    result = evaluate_run(run, figures=True, tasks=3, task_seed=5)
    tasks = result["tasks"]
    assert tasks["count"] == 3 and len(tasks["pairs"]) == 3
    held = task_set(load_world(PAPER)).held_out_tasks(3, seed=5)
    assert [p["start"] for p in tasks["pairs"]] == [list(t.start) for t in held]
    for pair in tasks["pairs"]:
        rows = pair["rows"]
        assert {"energy", "hasty", "safe", "potential_field", "constant_energy", "constant_hasty", "constant_safe"} <= set(rows)
        constant, learned = rows["constant_energy"]["energy"], rows["energy"]["energy"]
        assert np.isclose(pair["margins"]["energy_over_constant_pct"], 100 * (constant - learned) / constant, atol=1e-4)
        assert pair["claims"]["all_reach"] == all(rows[b]["reached"] for b in ("energy", "hasty", "safe"))
    summary = tasks["summary"]
    assert summary["all_arrive"]["of"] == 3 and summary["all_arrive"]["held"] == sum(p["claims"]["all_reach"] for p in tasks["pairs"])
    over = summary["over_controller"]["energy_over_controller_pct"]
    by_hand = [100 * (p["rows"]["potential_field"]["energy"] - p["rows"]["energy"]["energy"]) / p["rows"]["potential_field"]["energy"]
               for p in tasks["pairs"] if p["rows"]["energy"]["reached"]]
    assert over["n"] == len(by_hand) and (not by_hand or np.isclose(over["mean"], np.mean(by_hand), atol=1e-3))
    assert (run / "task-routes.png").stat().st_size > 10_000
    text = format_evaluation(result)
    assert "held-out tasks: 3 (start, target) pairs" in text and "energy saved [%]" in text and "over the controller alone" in text
    assert json.loads((run / "evaluation.json").read_text())["tasks"]["summary"] == summary
    # The world's own task is evaluated as before, beside the held-out pairs: as without them.
    alone = evaluate_run(run, figures=False, tasks=0)
    assert "tasks" not in alone and alone["behaviours"] == result["behaviours"] and alone["orderings"] == result["orderings"]


def test_each_held_out_pair_can_be_judged_against_its_own_optimum(tmp_path, monkeypatch):
    """--task-optimum solves the optimum of each pair's own world (start, heading and target): here the
    solver is replaced by one that records what it was asked and answers fixed figures, so that the
    gaps and the exceptions can be checked by hand (the solver itself is tested in test_optimum.py)."""
    import pmrobot.experiments.optimum.solve as optimum_module

    asked = []

    def fake(world, cfg, *args, **kwargs):
        asked.append((world.start_position, world.start_heading_deg, world.target_position))
        row = {"reached": True, "collisions": 0, "danger_time_s": 0.0}
        return {"energy": {**row, "energy": 0.1, "time_s": 30.0, "min_danger_distance_m": 1.0},
                "hasty": {**row, "energy": 0.5, "time_s": 5.0, "min_danger_distance_m": 1.0},
                "safe": {**row, "energy": 0.5, "time_s": 20.0, "min_danger_distance_m": 3.0}}

    monkeypatch.setattr(optimum_module, "optimum", fake)
    run = train(PAPER, dataclasses.replace(TASKS, trials=3), tmp_path / "run")
    result = evaluate_run(run, figures=False, tasks=2, task_optimum=True)
    held = task_set(load_world(PAPER)).held_out_tasks(2, seed=0)
    assert asked == [(t.start, t.heading_deg, t.target) for t in held]
    for pair in result["tasks"]["pairs"]:
        energy = pair["rows"]["energy"]
        if energy["reached"]:
            assert np.isclose(pair["optimum_gaps"]["energy"]["energy_pct"], 100 * (energy["energy"] / 0.1 - 1), atol=1e-2)
        assert pair["optimum"]["safe"]["min_danger_distance_m"] == 3.0 and "bar_halves" in pair and "room_closed" in pair
    assert set(result["tasks"]["summary"]["optimum_gaps"]) == {"energy", "hasty", "safe"}
    assert "gaps to each pair's reference optimum" in format_evaluation(result)
