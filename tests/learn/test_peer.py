"""The stock learner beside ours (`pmrobot peer`, pmrobot.learn.peer): Stable-Baselines3's PPO and DQN
on one objective, into run folders that open weights-only and that evaluate, compare, report and
sweep read beside the vector Q-net's. Tiny budgets: a few hundred environment steps."""

import csv
import json

import pytest

from pmrobot.cli import main
from pmrobot.learn.config import ConfigError, config_to_yaml, load_config, parse_config
from tests.paths import PAPER, config_file

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::UserWarning")
LEARNED = str(config_file("learned"))


class Payload:
    """An arbitrary object: unpickling it means importing and running this module's code."""


def _rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def ppo_run(tmp_path_factory):
    pytest.importorskip("stable_baselines3", reason="Stable-Baselines3 is not installed (pip install -e '.[ecosystem]')")
    out = tmp_path_factory.mktemp("peer") / "ppo-safe"
    assert main(["peer", "paper", "--algo", "ppo", "--objective", "safe", "--steps", "600", "--eval-every", "300",
                 "--config", LEARNED, "--seed", "3", "--out", str(out), "--quiet"]) == 0
    return out


def test_a_peer_run_folder_holds_what_ours_does_and_its_curve_against_env_steps(ppo_run):
    assert {"config.yaml", "world.yaml", "physics.json", "metrics.csv", "evals.csv", "model.pt"} <= {p.name for p in ppo_run.iterdir()}
    cfg = load_config(ppo_run / "config.yaml")
    assert (cfg.peer.algo, cfg.peer.objective, cfg.peer.steps, cfg.seed) == ("ppo", "safe", 600, 3)
    assert cfg.env == load_config(LEARNED).env  # the recipe's own environment
    evals = _rows(ppo_run / "evals.csv")
    assert [int(r["env_steps"]) for r in evals] == [300, 600, 900, 1200, 1500, 1800, 2048]  # PPO: one whole rollout of 2048 steps
    assert {r["behaviour"] for r in evals} == {"safe"}
    trials = _rows(ppo_run / "metrics.csv")
    assert trials and all(r["behaviour"] == "safe" for r in trials)
    assert 2048 - 400 < sum(int(r["steps"]) for r in trials) <= 2048  # the finished training episodes, each tallied once
    assert int(evals[-1]["trial"]) == len(trials)


def test_the_same_seed_gives_the_same_peer_run(ppo_run, tmp_path):
    again = tmp_path / "again"
    assert main(["peer", "paper", "--algo", "ppo", "--objective", "safe", "--steps", "600", "--eval-every", "300",
                 "--config", LEARNED, "--seed", "3", "--out", str(again), "--quiet"]) == 0
    assert (again / "evals.csv").read_text() == (ppo_run / "evals.csv").read_text()
    assert (again / "metrics.csv").read_text() == (ppo_run / "metrics.csv").read_text()


def test_the_policy_reloads_weights_only_and_drives_its_last_greedy_route(ppo_run):
    from pmrobot.learn.peer import load_peer

    cfg, env, policy = load_peer(ppo_run)
    ep = policy(env)
    last = _rows(ppo_run / "evals.csv")[-1]
    assert ep.steps == int(last["steps"])
    assert round(ep.min_danger_distance_m, 6) == float(last["min_danger_distance_m"])
    assert round(ep.energy, 6) == float(last["energy"])


def test_a_model_file_that_would_unpickle_code_is_refused(ppo_run, tmp_path):
    import shutil

    import torch

    from pmrobot.learn.peer import load_peer
    from pmrobot.learn.runfolder import RunFileError

    copy = tmp_path / "copy"
    shutil.copytree(ppo_run, copy)
    torch.save({"format": "pmrobot-run", "version": 1, "peer": "ppo", "policy": {"w": torch.zeros(1)}, "x": Payload()},
               copy / "model.pt")
    with pytest.raises(RunFileError, match="could run code"):
        load_peer(copy)
    torch.save({"format": "pmrobot-run", "version": 1, "peer": "ppo", "policy": {"w": torch.zeros(1)}}, copy / "model.pt")
    with pytest.raises(RunFileError, match="does not fit"):
        load_peer(copy)


def test_evaluate_reads_a_peer_beside_the_same_baselines(ppo_run, capsys):
    assert main(["evaluate", str(ppo_run), "--no-figures"]) == 0
    out = capsys.readouterr().out
    assert "constant_safe" in out and "potential_field" in out and "nan" not in out
    result = json.loads((ppo_run / "evaluation.json").read_text())
    assert set(result["behaviours"]) == {"safe", "potential_field", "constant_safe"}
    assert result["peer"] == {"algo": "ppo", "objective": "safe", "name": "PPO safe", "env_steps": 2048}
    assert "safe_beats_best_constant_by_margin" in result["orderings"] and "safe_beats_controller" in result["orderings"]
    assert set(result["room_closed"]) == {"safe"}
    assert result["optimum"] is not None  # the shipped optimum of paper with the learned recipe's torque box
    last = _rows(ppo_run / "evals.csv")[-1]
    assert result["behaviours"]["safe"]["min_danger_distance_m"] == pytest.approx(float(last["min_danger_distance_m"]))


def test_compare_puts_a_peer_beside_our_run(ppo_run, tmp_path, capsys):
    ours = tmp_path / "ours"
    assert main(["train", "paper", "--config", LEARNED, "--trials", "3", "--out", str(ours), "--quiet"]) == 0
    capsys.readouterr()
    assert main(["compare", str(ours), str(ppo_run), "--plot", str(tmp_path / "c.png"), "--by-steps", str(tmp_path / "s.png")]) == 0
    out = capsys.readouterr().out
    assert "### aligned: 1 run" in out and "### aligned · PPO safe (Stable-Baselines3): 1 run" in out
    assert (tmp_path / "c.png").exists() and (tmp_path / "s.png").exists()
    table = out[out.index("### At equal environment steps"):]
    from pmrobot.learn.runfolder import read_csv

    budget = sum(int(t["steps"]) for t in read_csv(ours / "metrics.csv"))
    assert f"Our learner's budget: the mean of its runs' training steps, {budget:,}" in table
    # the stock learner's row at our budget is its last greedy route within it (PPO evaluated every 300 steps)
    within = max(int(r["env_steps"]) for r in _rows(ppo_run / "evals.csv") if int(r["env_steps"]) <= budget)
    assert f"| aligned · PPO safe (Stable-Baselines3) | {within:,} (our learner's budget) |" in table
    assert "#### safe: least distance from danger [m] (best constant 1.59, optimum 2.32)" in table


def test_step_curves_count_our_training_steps_up_to_each_evaluation(tmp_path):
    from pmrobot.experiments.campaigns.by_steps import step_curve

    (tmp_path / "metrics.csv").write_text("trial,steps\n1,100\n2,50\n3,70\n")
    (tmp_path / "evals.csv").write_text(
        "trial,behaviour,time_s,energy,danger_time_s,min_danger_distance_m,reached,collisions\n"
        "0,safe,9,0.3,0,1.0,1,0\n0,energy,9,0.3,0,1.0,1,0\n2,safe,8,0.3,0,1.5,1,0\n3,safe,7,0.3,0,2.0,0,1\n")
    steps, ms = step_curve({"run": str(tmp_path)}, "safe")
    assert steps.tolist() == [0, 150, 220]
    assert [m["min_danger_distance_m"] for m in ms] == [1.0, 1.5, 2.0] and [m["reached"] for m in ms] == [True, True, False]


def test_dqn_peer_on_the_energy_objective(tmp_path):
    pytest.importorskip("stable_baselines3", reason="Stable-Baselines3 is not installed (pip install -e '.[ecosystem]')")
    out = tmp_path / "dqn"
    assert main(["peer", "paper", "--algo", "dqn", "--objective", "energy", "--steps", "400", "--eval-every", "0",
                 "--config", LEARNED, "--out", str(out), "--quiet"]) == 0
    assert [int(r["env_steps"]) for r in _rows(out / "evals.csv")] == [400]
    assert main(["evaluate", str(out), "--no-figures"]) == 0
    assert set(json.loads((out / "evaluation.json").read_text())["behaviours"]) == {"energy", "potential_field", "constant_energy"}


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--algo", "sac", "--objective", "safe"], "invalid choice: 'sac'"),
        (["--algo", "ppo", "--objective", "speed"], "invalid choice: 'speed'"),
        (["--algo", "ppo", "--objective", "safe", "--steps", "0"], "--steps: must be at least 1"),
        (["--algo", "ppo", "--objective", "safe", "--steps", "99999999999"], "--steps: must be in [1, 10,000,000]"),
        (["--algo", "ppo", "--objective", "safe", "--steps", "100000", "--eval-every", "1"], "at most 10,000"),
        (["--objective", "safe"], "--algo"),
    ],
)
def test_bad_peer_options_get_one_line(argv, fragment, capsys):
    assert main(["peer", PAPER, *argv]) == 1
    err = capsys.readouterr().err.strip()
    assert fragment in err and "\n" not in err and "Traceback" not in err


def test_a_peer_never_writes_into_an_existing_run(tmp_path, capsys):
    (tmp_path / "taken").mkdir()
    (tmp_path / "taken" / "mine.txt").write_text("keep")
    assert main(["peer", PAPER, "--algo", "ppo", "--objective", "safe", "--steps", "10", "--out", str(tmp_path / "taken")]) == 1
    assert "already exists and is not empty" in capsys.readouterr().err
    assert (tmp_path / "taken" / "mine.txt").read_text() == "keep"


def test_a_config_with_tasks_is_refused_for_a_peer(tmp_path, capsys):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("env: {tasks: true}\n")
    assert main(["peer", PAPER, "--algo", "ppo", "--objective", "safe", "--steps", "10", "--config", str(cfg)]) == 1
    assert "env.tasks" in capsys.readouterr().err


def test_the_peer_section_is_checked_and_written_only_for_peers():
    with pytest.raises(ConfigError) as info:
        parse_config("peer:\n  algo: sac\n  gamma: 1.0\n", "c.yaml")
    text = "\n".join(map(str, info.value.problems))
    assert "peer.algo" in text and "'sac' is not one of none, ppo, dqn" in text and "peer.gamma" in text
    plain = parse_config("seed: 2\n")
    assert "peer" not in config_to_yaml(plain)
    peer = parse_config("peer: {algo: dqn, objective: hasty}\n")
    assert parse_config(config_to_yaml(peer)) == peer and "peer:" in config_to_yaml(peer)


def test_a_sweep_names_peer_cells_and_report_reads_them_beside_ours(tmp_path, capsys):
    pytest.importorskip("stable_baselines3", reason="Stable-Baselines3 is not installed (pip install -e '.[ecosystem]')")
    sweep = tmp_path / "s.yaml"
    sweep.write_text(f"name: s\nworlds: [{PAPER}]\nconfigs: [{LEARNED}]\nseeds: [0]\ntrials: 3\n"
                     "grid:\n  peer.algo: [none, ppo]\n  peer.steps: [300]\n  peer.eval_every: [0]\n")
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out), "--workers", "1"]) == 0
    cells = sorted(p.name for p in (out / "cells").iterdir())
    assert cells == ["paper-learned-algo=none-steps=300-eval_every=0-seed0", "paper-learned-algo=ppo-steps=300-eval_every=0-seed0"]
    peer_cell = out / "cells" / cells[1]
    assert json.loads((peer_cell / "evaluation.json").read_text())["peer"]["name"] == "PPO safe"
    assert main(["sweep", str(sweep), "--out", str(out), "--list"]) == 0
    assert capsys.readouterr().out.count(": complete") == 2
    assert main(["report", str(out)]) == 0
    report = (out / "report.md").read_text()
    assert "algo=ppo" in report and "algo=none" in report
