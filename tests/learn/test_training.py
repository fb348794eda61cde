"""Training: the schedule, determinism, resume, refusal, and the train/evaluate CLI on a tiny budget."""

import dataclasses
import json
import re
import subprocess
import sys

import pytest
import torch

from pmrobot.learn.config import TrainConfig, load_config
from pmrobot.learn.runfolder import read_csv
from pmrobot.learn.training import TrainingRefused, schedule, train, train_seeds
from tests.paths import ROOT, config_file
from tests.processes import training_with_a_checkpoint

TINY = TrainConfig(trials=6, eval_every=3, checkpoint_every=2)
PAPER = str(ROOT / "worlds" / "paper.yaml")


def test_schedule_takes_behaviours_in_turn_and_every_other_is_random():
    got = [schedule(t) for t in range(12)]
    assert [b for b, _ in got] == [0, 1, 2] * 4
    assert [r for _, r in got] == [False] * 3 + [True] * 3 + [False] * 3 + [True] * 3
    for behaviour in range(3):
        mine = [r for b, r in got if b == behaviour]
        assert mine == [False, True, False, True], "each behaviour alternates greedy and random trials"


def test_same_seed_same_metrics(tmp_path):
    a = train(PAPER, TINY, tmp_path / "a")
    b = train(PAPER, TINY, tmp_path / "b")
    assert (a / "metrics.csv").read_text() == (b / "metrics.csv").read_text()
    assert (a / "evals.csv").read_text() == (b / "evals.csv").read_text()
    c = train(PAPER, dataclasses.replace(TINY, seed=1), tmp_path / "c")
    assert (a / "metrics.csv").read_text() != (c / "metrics.csv").read_text()


def test_run_folder_contents(tmp_path):
    run = train(PAPER, TINY, tmp_path / "run")
    assert {p.name for p in run.iterdir()} >= {"config.yaml", "world.yaml", "physics.json", "metrics.csv", "evals.csv", "checkpoint.pt", "model.pt"}
    import pymunk

    physics = json.loads((run / "physics.json").read_text())
    assert physics["passed"] is True and physics["pymunk"] == pymunk.version and physics["dt"] == TINY.env.dt
    assert len(physics["scenarios"]) >= 15 and all(s["max_errors"]["x"] <= s["tolerances"]["x"] for s in physics["scenarios"])
    rows = read_csv(run / "metrics.csv")
    assert [int(r["trial"]) for r in rows] == list(range(1, 7))
    assert set(rows[0]) >= {"trial", "behaviour", "steps", "return_energy", "return_hasty", "return_safe", "energy", "time_s", "reached", "danger_time_s"}
    assert load_config(run / "config.yaml") == TINY


def test_a_ctrl_c_as_the_last_trial_ends_still_stops(tmp_path):
    """The signal lands after the last trial, before training returns: the model is saved, and the
    caller still hears of the stop (a sweep must not go on to evaluate; it once did)."""
    import os
    import signal

    from pmrobot.learn.rollouts import Interrupted

    def progress(done, total, episode, rate):
        if done == total:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(Interrupted):
        train(PAPER, dataclasses.replace(TINY, eval_every=0), tmp_path / "run", progress=progress)
    assert (tmp_path / "run" / "model.pt").exists()


def test_a_target_network_of_tau_one_is_no_target_network_and_resumes_exactly(tmp_path):
    """target_tau 1: the target is the nets as they were before each update, which is what the paper's
    learner bootstraps from, so the runs are the same; a smaller tau differs, and its target survives
    a resume (it is in the checkpoint)."""
    plain = train(PAPER, TINY, tmp_path / "plain")
    one = train(PAPER, dataclasses.replace(TINY, learner=dataclasses.replace(TINY.learner, target_tau=1.0)), tmp_path / "one")
    assert (plain / "metrics.csv").read_text() == (one / "metrics.csv").read_text()
    slow = dataclasses.replace(TINY, learner=dataclasses.replace(TINY.learner, target_tau=0.01))
    whole = train(PAPER, slow, tmp_path / "whole")
    assert (whole / "metrics.csv").read_text() != (plain / "metrics.csv").read_text()
    part = train(PAPER, slow, tmp_path / "part", stop_after=3)
    assert "target" in torch.load(part / "checkpoint.pt", weights_only=False)["learner"]
    train(None, None, part, resume=True)
    assert (whole / "metrics.csv").read_text() == (part / "metrics.csv").read_text()


def test_experience_replay_learns_otherwise_and_resumes_exactly(tmp_path):
    """learner.replay: each step adds a replayed update, so the run differs from the paper's learner;
    the memory is in the checkpoint, so that a resumed run equals an uninterrupted one."""
    plain = train(PAPER, TINY, tmp_path / "plain")
    replayed = dataclasses.replace(TINY, learner=dataclasses.replace(TINY.learner, replay=8, replay_capacity=500))
    whole = train(PAPER, replayed, tmp_path / "whole")
    assert (whole / "metrics.csv").read_text() != (plain / "metrics.csv").read_text()
    part = train(PAPER, replayed, tmp_path / "part", stop_after=3)
    memory = torch.load(part / "checkpoint.pt", weights_only=True)["learner"]["replay"]
    assert 0 < memory["count"] and len(memory["states"]) == min(memory["count"], 500)
    train(None, None, part, resume=True)
    assert (whole / "metrics.csv").read_text() == (part / "metrics.csv").read_text()
    assert (whole / "evals.csv").read_text() == (part / "evals.csv").read_text()


def test_resume_equals_uninterrupted(tmp_path):
    whole = train(PAPER, TINY, tmp_path / "whole")
    part = train(PAPER, TINY, tmp_path / "part", stop_after=5)  # stopped after trial 5, between checkpoints
    assert torch.load(part / "checkpoint.pt", weights_only=False)["trial"] == 5
    assert not (part / "model.pt").exists()
    train(None, None, part, resume=True)
    assert (whole / "metrics.csv").read_text() == (part / "metrics.csv").read_text()
    assert (whole / "evals.csv").read_text() == (part / "evals.csv").read_text()
    a, b = torch.load(whole / "model.pt")["net"], torch.load(part / "model.pt")["net"]
    assert all(torch.equal(a[k], b[k]) for k in a)


def _same_run(a, b) -> None:
    for name in ("config.yaml", "world.yaml", "metrics.csv", "evals.csv"):
        assert (a / name).read_text() == (b / name).read_text(), name
    x, y = torch.load(a / "model.pt")["net"], torch.load(b / "model.pt")["net"]
    assert all(torch.equal(x[k], y[k]) for k in x)


@pytest.mark.parametrize("recipe", ["paper", "aligned"])
def test_seeds_side_by_side_equal_seeds_trained_alone(tmp_path, recipe):
    base = load_config(config_file(recipe))
    cfgs = [dataclasses.replace(base, trials=6, eval_every=3, checkpoint_every=2, seed=s) for s in (0, 1, 2)]
    together = train_seeds(PAPER, cfgs, [tmp_path / f"together{c.seed}" for c in cfgs])
    for cfg, run in zip(cfgs, together):
        _same_run(run, train(PAPER, cfg, tmp_path / f"alone{cfg.seed}"))


def test_seeds_side_by_side_resume(tmp_path):
    cfgs = [dataclasses.replace(TINY, seed=s) for s in (4, 5)]
    whole = train_seeds(PAPER, cfgs, [tmp_path / f"whole{c.seed}" for c in cfgs])
    part = train_seeds(PAPER, cfgs, [tmp_path / f"part{c.seed}" for c in cfgs], stop_after=3)
    assert all(not (p / "model.pt").exists() for p in part)
    train_seeds(None, [None, None], part, resume=True)
    for a, b in zip(whole, part):
        _same_run(a, b)


def test_seeds_side_by_side_must_share_every_setting_but_the_seed(tmp_path):
    with pytest.raises(TrainingRefused, match=r"share the world\(s\) and every setting but the seed"):
        train_seeds(PAPER, [TINY, dataclasses.replace(TINY, seed=1, trials=7)], [tmp_path / "a", tmp_path / "b"])


def test_never_overwrites_a_run(tmp_path):
    (tmp_path / "taken").mkdir()
    (tmp_path / "taken" / "notes.txt").write_text("mine")
    with pytest.raises(TrainingRefused, match="already exists"):
        train(PAPER, TINY, tmp_path / "taken")
    assert (tmp_path / "taken" / "notes.txt").read_text() == "mine"


def test_refuses_to_train_when_the_cross_check_fails(tmp_path, monkeypatch):
    from pmrobot.physics.simulation import Simulation

    original = Simulation.__init__

    def wrong(self, *args, **kwargs):
        original(self, *args, **kwargs)
        self.body.moment *= 2
        self.moment *= 2

    monkeypatch.setattr(Simulation, "__init__", wrong)
    with pytest.raises(TrainingRefused, match="cross-check failed"):
        train(PAPER, TINY, tmp_path / "run")
    assert not (tmp_path / "run").exists()


def run_cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "pmrobot.cli", *args], capture_output=True, text=True, cwd=ROOT, **kw)


@pytest.mark.expensive
def test_train_and_evaluate_cli_end_to_end(tmp_path):
    run = tmp_path / "run"
    proc = run_cli("train", "paper", "--config", str(ROOT / "train" / "paper.yaml"), "--trials", "3", "--seed", "2", "--out", str(run))
    assert proc.returncode == 0, proc.stderr
    assert "] 3/3 safe " in proc.stderr, proc.stderr  # the progress bar's last line
    proc = run_cli("evaluate", str(run), "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["world"] == "paper" and out["recipe"] == "paper" and out["seed"] == 2
    assert set(out["behaviours"]) == {"energy", "hasty", "safe", "potential_field", "constant_energy", "constant_hasty", "constant_safe"}
    assert {f"{b}_beats_best_constant_{how}" for b in ("energy", "hasty", "safe") for how in ("at_all", "by_margin")} <= set(out["orderings"])
    assert {f"{b}_beats_constant_or_near_optimum" for b in ("energy", "hasty", "safe")} <= set(out["orderings"])  # the bar's rule, its own flag
    assert set(out["bar_halves"]) == set(out["room_closed"]) == {"energy", "hasty", "safe"}
    for metrics in out["behaviours"].values():
        assert set(metrics) >= {"reached", "time_s", "energy", "danger_time_s", "min_danger_distance_m", "collisions", "path_length_m"}
    for figure in ("trajectories.png", "torques.png", "learning_curves.png"):
        assert (run / figure).stat().st_size > 10_000
    assert out["behaviours"]["potential_field"]["reached"] is True
    # The paper world's shipped optimum is found by its geometry and torque box, and no row beats it.
    assert out["optimum"]["source"] == "shipped: paper.json" and out["beats_optimum"] == []
    assert out["optimum_gaps"]["constant_hasty"]["time_pct"] > -2.0
    proc = run_cli("evaluate", str(run), "--no-figures")
    assert proc.returncode == 0 and "gap to the reference optimum (shipped: paper.json" in proc.stdout
    assert re.search(r"physics: pymunk [\d.]+ against the paper's model, (\d+)/\1 scenarios within tolerance; worst \|x\|,\|y\| ", proc.stdout), proc.stdout
    (run / "physics.json").write_text("{not json")
    proc = run_cli("evaluate", str(run), "--no-figures")
    assert proc.returncode == 1 and "physics.json: not a physics certificate" in proc.stderr and proc.stderr.count("\n") == 1
    other = tmp_path / "gap.json"
    other.write_text((ROOT / "worlds" / "optima" / "gap.json").read_text())
    proc = run_cli("evaluate", str(run), "--no-figures", "--optimum", str(other))
    assert proc.returncode == 1 and "not of this run's world 'paper'" in proc.stderr and proc.stderr.count("\n") == 1
    proc = run_cli("train", "paper", "--trials", "3", "--out", str(run))
    assert proc.returncode == 1 and "already exists" in proc.stderr
    proc = run_cli("compare", str(run))
    assert proc.returncode == 0 and "| energy |" in proc.stdout


@pytest.mark.expensive
def test_train_cli_bad_input(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("learner: {gamma: 2}\n")
    proc = run_cli("train", "paper", "--config", str(bad), "--out", str(tmp_path / "r"))
    assert proc.returncode == 1 and f"{bad}:1:18: learner.gamma: must be in [0, 1)" in proc.stderr
    proc = run_cli("train")
    assert proc.returncode == 1 and "give a WORLD" in proc.stderr
    proc = run_cli("evaluate", str(tmp_path))
    assert proc.returncode == 1 and "Traceback" not in proc.stderr


def test_resume_takes_no_new_configuration(tmp_path):
    proc = run_cli("train", "paper", "--resume", str(tmp_path))
    assert proc.returncode == 1 and "give only --trials" in proc.stderr
    proc = run_cli("train", "--resume", str(tmp_path))
    assert proc.returncode == 1 and "Traceback" not in proc.stderr




@pytest.mark.expensive
def test_ctrl_c_keeps_the_last_checkpoint_and_resume_finishes_the_run(tmp_path):
    import signal

    proc, run = training_with_a_checkpoint(tmp_path, "trials: 400\ncheckpoint_every: 3\neval_every: 0\n")
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "pmrobot train --resume" in err and "Traceback" not in err and "Exception ignored" not in err
    state = torch.load(run / "checkpoint.pt", weights_only=False)
    assert 0 < state["trial"] < 400, "stopped at the end of the running trial, which is kept"
    assert len(read_csv(run / "metrics.csv")) == state["trial"], "the CSV matches the checkpoint"
    assert not (run / "model.pt").exists()
    proc = run_cli("train", "--resume", str(run), "--trials", str(state["trial"] + 3), "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert len(read_csv(run / "metrics.csv")) == state["trial"] + 3 and (run / "model.pt").exists()


REFERENCE_RUNS = {
    # (steps, return_energy, return_hasty, return_safe, energy) of trials 1-6, seed 0, recorded with the
    # code that made the README's tables. A change that moves them changes what training computes: it
    # needs a reason, and the tables rerun (pmrobot sweep train/studies/ablation/ablation.yaml && pmrobot report runs/ablation;
    # pmrobot sweep train/studies/worlds/worlds.yaml && pmrobot report runs/worlds).
    "paper": [
        (221, 387.234515, 719.809946, -7569.453399, 0.350675),
        (200, 288.561205, 670.840189, -7271.777145, 0.412653),
        (137, 182.031904, 609.740826, -4187.587429, 0.350252),
        (160, 241.819561, 643.920322, -4890.351233, 0.342093),
        (159, 236.830272, 640.047306, -5223.425456, 0.350305),
        (164, 252.695379, 651.526786, -5094.543685, 0.341624),
    ],
    "aligned-straight": [  # the aligned recipe before the cost-to-go fields: the ablation's figures
        (200, 54.112975, -1.467851, 128.509382, 0.346606),
        (130, 56.263643, 68.863964, 124.911652, 0.342241),
        (207, 55.279736, -8.735829, 127.240101, 0.343163),
        (161, 50.240473, 37.087165, 125.029086, 0.354832),
        (158, 55.844768, 40.730955, 125.836738, 0.342927),
        (159, 56.480553, 39.19988, 124.908548, 0.340126),
    ],
    "aligned": [  # a controller per behaviour, safe's length cost, wheel-priced fields, danger margin (train/studies/worlds/README.md)
        (140, 3.43927, -26.428019, -62.567379, 0.264319),
        (98, -0.222122, 15.571981, -56.323034, 0.273106),
        (177, -19.886015, -63.428019, 4.740063, 0.320299),
        (112, 2.443098, 1.528971, -52.82013, 0.266606),
        (115, 1.26842, -1.428019, -53.369085, 0.269529),
        (143, -32.554866, -39.428019, -5.928783, 0.326704),
    ],
}


@pytest.mark.parametrize("recipe", sorted(REFERENCE_RUNS))
def test_reference_run_is_unchanged(recipe, tmp_path):
    cfg = dataclasses.replace(load_config(config_file(recipe)), trials=6, eval_every=3)
    rows = read_csv(train(PAPER, cfg, tmp_path / "run") / "metrics.csv")
    got = [(int(r["steps"]), float(r["return_energy"]), float(r["return_hasty"]), float(r["return_safe"]), float(r["energy"])) for r in rows]
    for trial, (g, want) in enumerate(zip(got, REFERENCE_RUNS[recipe]), start=1):
        assert g[0] == want[0], f"trial {trial}: steps"
        assert g[1:] == pytest.approx(want[1:], rel=1e-4, abs=1e-4), f"trial {trial}"


PREVIOUS_ALIGNED = {
    # train/aligned.yaml as it was before a later setting was added: those settings, turned off, and
    # what trials 1-6 computed then. Training with them off is that recipe step for step, so the
    # sweeps made with it stand for that arm (train/studies/worlds/README.md).
    "one-controller": (  # one controller for all behaviours: the recipe-steps sweep's behaviour_fields=false arm
        {"field_terrain_at": "centre", "field_danger_margin_m": 0.0, "behaviour_fields": False, "safe_length_cost": False},
        [
            (136, 2.534655, -25.263915, 29.778639, 0.259683),
            (99, -0.382795, 11.803732, 28.135486, 0.266848),
            (140, 3.319281, -29.2198, 35.082037, 0.257906),
            (110, 0.981686, 0.795029, 33.680294, 0.263552),
            (111, 1.678918, -0.214684, 36.230638, 0.261855),
            (111, 0.601467, -0.170737, 37.243596, 0.264547),
        ],
    ),
    "no-danger-margin": (  # the previous worlds sweep ("without the danger margin", train/studies/worlds/danger-margin.yaml)
        {"field_danger_margin_m": 0.0},
        [
            (138, 3.199198, -25.835891, -67.164338, 0.261516),
            (99, 0.599309, 13.194827, -67.397126, 0.267829),
            (177, -21.029275, -64.804782, 4.637874, 0.319739),
            (111, 2.036905, 1.195218, -59.224719, 0.26438),
            (113, 1.666486, -0.804782, -58.566208, 0.265269),
            (145, -24.894527, -32.819255, 3.120989, 0.328981),
        ],
    ),
}


@pytest.mark.parametrize("arm", sorted(PREVIOUS_ALIGNED))
def test_a_previous_aligned_recipe_computes_as_before(arm, tmp_path):
    settings, want_rows = PREVIOUS_ALIGNED[arm]
    cfg = load_config(ROOT / "train" / "aligned.yaml")
    env, controller, rewards = cfg.env, cfg.env.controller, cfg.env.rewards
    pick = lambda obj: {k: v for k, v in settings.items() if hasattr(obj, k)}  # noqa: E731
    assert sum(len(pick(obj)) for obj in (env, controller, rewards)) == len(settings), "a setting no section has"
    env = dataclasses.replace(
        env, **pick(env), controller=dataclasses.replace(controller, **pick(controller)), rewards=dataclasses.replace(rewards, **pick(rewards))
    )
    rows = read_csv(train(PAPER, dataclasses.replace(cfg, trials=6, eval_every=3, env=env), tmp_path / "run") / "metrics.csv")
    got = [(int(r["steps"]), float(r["return_energy"]), float(r["return_hasty"]), float(r["return_safe"]), float(r["energy"])) for r in rows]
    for trial, (g, want) in enumerate(zip(got, want_rows), start=1):
        assert g[0] == want[0], f"trial {trial}: steps"
        assert g[1:] == pytest.approx(want[1:], rel=1e-4, abs=1e-4), f"trial {trial}"


CORRIDOR = """
name: corridor
bounds: [[0, 0], [6, 2]]
start: {position: [0.6, 1], heading_deg: 0}
target: {position: [5.4, 1], radius: 0.3}
regions: []
"""


@pytest.mark.expensive
def test_a_short_run_learns_to_beat_the_controller_alone(tmp_path):
    """A learning check that can fail: 30 trials of the aligned recipe on a 6 m corridor. The hasty
    behaviour must be faster than the controller alone and the energy behaviour cheaper, in most of
    three seeds (at this budget seeds 0 and 2 learn it and seed 1 does not: hasty then drives no faster)."""
    from pmrobot.experiments.evaluation.run import evaluate_run

    world = tmp_path / "corridor.yaml"
    world.write_text(CORRIDOR)
    wins = 0
    for seed in (0, 1, 2):
        cfg = dataclasses.replace(load_config(ROOT / "train" / "aligned.yaml"), trials=30, eval_every=0, seed=seed)
        b = evaluate_run(train(world, cfg, tmp_path / f"seed{seed}"), figures=False)["behaviours"]
        pf = b["potential_field"]
        wins += b["hasty"]["time_s"] < pf["time_s"] and b["energy"]["energy"] < pf["energy"]
    assert wins >= 2, f"only {wins} of 3 seeds beat the controller alone"


@pytest.mark.expensive
def test_a_second_ctrl_c_stops_a_long_trial_now_and_the_run_resumes(tmp_path):
    """Real signals on a run whose trials take seconds (a 2 ms step: 8,000 steps or more a trial):
    the first Ctrl-C says at once that it stops at the trial's end, the second within 5 s stops now,
    exit 130, the last checkpoint intact and the lock released; --resume then goes on from it."""
    import signal
    import time

    from pmrobot.learn.runfolder import LOCK_NAME, load_checkpoint

    config = tmp_path / "long.yaml"
    config.write_text("trials: 1000\ncheckpoint_every: 1\neval_every: 0\nenv: {dt: 0.002, time_limit_s: 40}\n")
    run = tmp_path / "run"
    command = [sys.executable, "-m", "pmrobot.cli", "train", PAPER, "--config", str(config), "--out", str(run), "--quiet"]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not (run / "checkpoint.pt").exists() and time.time() < deadline:
        time.sleep(0.1)
    assert (run / "checkpoint.pt").exists(), "the first trial's checkpoint"
    time.sleep(0.5)  # inside the second trial
    proc.send_signal(signal.SIGINT)
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    sent = time.monotonic()
    _, err = proc.communicate(timeout=30)
    assert time.monotonic() - sent < 5.0, "stopped within 5 s of the second Ctrl-C"
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert "SIGINT: stopping at the end of this trial" in err and "SIGINT again: stopping now" in err, err
    assert "the last checkpoint stands; continue with: pmrobot train --resume" in err, err
    assert not (run / LOCK_NAME).exists(), "the lock is released"
    done = load_checkpoint(run / "checkpoint.pt")["trial"]
    assert done >= 1 and len(read_csv(run / "metrics.csv")) == done
    resumed = subprocess.run([sys.executable, "-m", "pmrobot.cli", "train", "--resume", str(run), "--trials", str(done + 1), "--quiet"],
                             capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    assert len(read_csv(run / "metrics.csv")) == done + 1 and (run / "model.pt").exists()


def test_a_trial_past_its_bound_is_reported_while_it_runs(monkeypatch, capfd):
    import time

    from pmrobot.learn import training

    monkeypatch.setattr(training, "MIN_SLOW_TRIAL_S", 0.2)
    run = training._SeedRun(cfg=TrainConfig(), run_dir=ROOT / "runs" / "slow", world_paths=None, resume=False, saved=None)
    run.trial_began = time.monotonic()
    with training._TrialWatch([run], max_steps=1, poll_s=0.05):
        time.sleep(0.5)
    err = capfd.readouterr().err
    assert "trial 1 has run" in err and "past its bound of 0 s" in err and "twice stops now" in err
    assert err.count("has run") == 1, "once per trial"


def test_seed_lists_are_bounded():
    from pmrobot.learn.config import parse_seeds

    assert len(parse_seeds("0-999")) == 1000
    with pytest.raises(ValueError, match="more than 1,000 seeds"):
        parse_seeds("0-100000000")


def test_n_step_returns_learn_otherwise_and_resume_exactly(tmp_path):
    """learner.n_step: the run differs from the one-step learner's; nothing is pending between trials,
    so a run stopped between checkpoints and resumed equals an uninterrupted one."""
    plain = train(PAPER, TINY, tmp_path / "plain")
    n_step = dataclasses.replace(TINY, learner=dataclasses.replace(TINY.learner, n_step=5))
    whole = train(PAPER, n_step, tmp_path / "whole")
    assert (whole / "metrics.csv").read_text() != (plain / "metrics.csv").read_text()
    part = train(PAPER, n_step, tmp_path / "part", stop_after=3)
    train(None, None, part, resume=True)
    _same_run(whole, part)
