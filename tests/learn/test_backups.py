"""The safe objective's backups: each against a hand-computed case, the same function in numpy and torch,
the fitted learner's stored margins, the online learner's one-step target, constant trials, and the settings' checks."""

import dataclasses

import numpy as np
import pytest
import torch

from pmrobot.learn.backups import backup, backup_kinds, maximin_backup, safe_margin, sum_backup
from pmrobot.learn.config import ConfigError, TrainConfig, load_config, parse_config
from pmrobot.learn.fitted import FittedLearner
from pmrobot.learn.learner import Learner
from pmrobot.learn.learner_config import LearnerConfig
from tests.paths import ROOT


def test_sum_and_maximin_against_hand_computed_values():
    # a transition of 3 steps at gamma 0.9 (reach 0.729) whose least margin was 1.2 m, with max_a Q(s', a) = 0.5 m:
    # (1 - 0.729) 1.2 + 0.729 min(1.2, 0.5) = 0.3252 + 0.3645 = 0.6897
    assert maximin_backup(1.2, 0.729, 0.5) == pytest.approx(0.6897)
    assert maximin_backup(1.2, 0.729, 2.0) == pytest.approx(1.2)  # the future is safer: the margin so far
    assert maximin_backup(1.2, 0.0, 0.5) == pytest.approx(1.2)  # terminal: the margin so far
    assert sum_backup(-3.0, 0.729, 10.0) == pytest.approx(4.29)
    returns = np.array([[-3.0, -1.0, 1.2], [2.0, 1.0, 0.4]])
    reach = np.array([[0.729, 0.512, 0.729], [0.0, 0.0, 0.0]])
    best = np.array([[10.0, 4.0, 0.5], [7.0, 7.0, 7.0]])
    want = np.array([[4.29, 1.048, 0.6897], [2.0, 1.0, 0.4]])
    assert backup(returns.copy(), reach, best, backup_kinds("maximin", 3)) == pytest.approx(want)
    assert backup(returns.copy(), reach, best, backup_kinds("sum", 3))[:, 2] == pytest.approx([1.2 + 0.729 * 0.5, 0.4])
    as_torch = backup(torch.tensor(returns), torch.tensor(reach), torch.tensor(best), ("sum", "sum", "maximin"))
    assert as_torch.numpy() == pytest.approx(want)


def test_the_margin_is_the_capped_distance_and_a_contact_counts_below_touching_danger():
    assert safe_margin(1.7, False, 3.0, -1.0) == 1.7
    assert safe_margin(4.5, False, 3.0, -1.0) == 3.0
    assert safe_margin(0.0, False, 3.0, -1.0) == 0.0
    assert safe_margin(2.0, True, 3.0, -1.0) == -1.0
    # inside danger: 0 whatever the depth by default; minus the depth with safe_inside_depth 1 (a signed distance)
    assert safe_margin(0.0, False, 3.0, -1.0, depth=0.4) == 0.0
    assert safe_margin(0.0, False, 3.0, -1.0, depth=0.4, inside_depth=1.0) == pytest.approx(-0.4)
    assert safe_margin(0.0, False, 3.0, -1.0, depth=0.4, inside_depth=2.5) == pytest.approx(-1.0)
    assert safe_margin(1.7, False, 3.0, -1.0, depth=0.0, inside_depth=1.0) == 1.7
    assert safe_margin(0.0, True, 3.0, -1.0, depth=0.4, inside_depth=1.0) == -1.0


def _fitted(safe_backup: str, hold: int = 3) -> FittedLearner:
    cfg = LearnerConfig(kind="fitted", safe_backup=safe_backup, action_hold=hold, gamma=0.9)
    return FittedLearner(cfg, 0.008, np.zeros(4), np.ones(4), 3, seeds=(0,))


def _step(learner, rewards, terminal=False, ended=False):
    z = np.zeros((1, 4), dtype=np.float32)
    return learner.step(z, np.zeros((1, 2)), np.array([rewards], dtype=np.float32), z, np.array([terminal]), np.ones((1, 3), dtype=np.float32), np.array([ended]))


def test_the_fitted_store_keeps_a_holds_least_margin_and_ends_a_cut_off_run_for_safe():
    learner = _fitted("maximin")
    for r in ([1.0, 1.0, 2.0], [1.0, 1.0, 0.7], [1.0, 1.0, 1.5]):
        _step(learner, r)
    store = learner.stores[0]
    assert store.filled("returns")[0] == pytest.approx([1 + 0.9 + 0.81, 1 + 0.9 + 0.81, 0.7])  # sums, and safe's least margin
    assert store.filled("reach")[0] == pytest.approx([0.729, 0.729, 0.729])
    _step(learner, [1.0, 1.0, 2.5])
    _step(learner, [1.0, 1.0, -1.0], ended=True)  # cut off by the time limit (not terminal)
    assert store.filled("returns")[1][2] == pytest.approx(-1.0)
    assert store.filled("reach")[1] == pytest.approx([0.81, 0.81, 0.0])  # energy and hasty bootstrap; safe ends there
    summed = _fitted("sum")
    for r in ([1.0, 1.0, 2.0], [1.0, 1.0, 0.7], [1.0, 1.0, 1.5]):
        _step(summed, r)
    assert summed.stores[0].filled("returns")[0][2] == pytest.approx(2 + 0.9 * 0.7 + 0.81 * 1.5)


def test_the_online_learner_moves_safe_towards_the_maximin_target():
    cfg = LearnerConfig(kind="online", safe_backup="maximin", gamma=0.9, lr=0.0)
    learner = Learner(cfg, 0.004, np.zeros(14), np.ones(14), 3, seeds=(0,))
    learner.track_td = True
    states = np.zeros((1, 14), dtype=np.float32)
    q_before = learner.q_grid(states)[0]
    q_sa = learner.q_grid(states)[0][:, 12]  # (u_qr, u_ql) = (0, 0) is the grid's middle
    rewards = np.array([[0.3, 0.2, 1.4]], dtype=np.float32)
    learner.step(states, np.zeros((1, 2)), rewards, states, np.array([False]), np.ones((1, 3), dtype=np.float32))
    best = q_before.max(axis=1)
    want = [0.3 + 0.9 * best[0] - q_sa[0], 0.2 + 0.9 * best[1] - q_sa[1], 0.1 * 1.4 + 0.9 * min(1.4, best[2]) - q_sa[2]]
    assert learner.take_td_error(0) == pytest.approx(np.abs(want), rel=1e-5)


def test_safe_backup_settings_are_checked():
    for text, message in [
        ("learner: {safe_backup: minimax}", "'minimax' is not one of sum, maximin"),
        ("learner: {safe_margin_cap_m: 0}", "must be in (0, 1000] m"),
        ("learner: {safe_contact_margin: 1}", "must be in [-1000, 0]"),
        ("learner: {safe_inside_depth: -1}", "must be in [0, 100]"),
        ("learner: {safe_timeout_margin: 0.5}", "must be in [-1000, 0]"),
        ("learner: {safe_backup: maximin, n_step: 5}", "needs learner.n_step 1 and learner.replay 0"),
    ]:
        with pytest.raises(ConfigError) as info:
            parse_config(text, "c.yaml")
        assert message in str(info.value), (text, str(info.value))
    assert parse_config("learner: {kind: fitted, safe_backup: maximin}").learner.safe_backup == "maximin"
    with pytest.raises(ConfigError, match="n-step targets of the fitted learner need learner.safe_backup sum"):
        parse_config("learner: {kind: fitted, safe_backup: maximin, n_step: 5}")  # a least margin does not chain over holds


@pytest.mark.parametrize("kind", ["fitted", "online"])
def test_a_run_with_constant_trials_and_the_maximin_backup_learns_and_is_deterministic(kind, tmp_path):
    from pmrobot.learn.runfolder import load_checkpoint
    from pmrobot.learn.training import constant_trials, train

    cfg = load_config(ROOT / "train" / ("learned.yaml" if kind == "fitted" else "learned-online.yaml"))
    learner = dataclasses.replace(cfg.learner, safe_backup="maximin", constant_trials=True, fit_every=1)
    cfg = dataclasses.replace(cfg, trials=2, eval_every=0, checkpoint_every=1, learner=learner)
    assert len(constant_trials(cfg, np.zeros((25, 2)))) == 25  # one shared controller, cross-criticism: one pass
    assert len(constant_trials(dataclasses.replace(cfg, learner=dataclasses.replace(learner, cross_criticism=False)), np.zeros((25, 2)))) == 75
    runs = [train("paper", cfg, tmp_path / f"run{i}") for i in range(2)]
    states = [load_checkpoint(r / "checkpoint.pt") for r in runs]
    if kind == "fitted":  # 25 episodes of 80 or more steps, then two trials
        assert states[0]["learner"]["store"]["count"] > 25 * 80 / cfg.learner.action_hold, "the constants' episodes are in the store"
    nets = [s["learner"]["net"] for s in states]
    assert nets[0].keys() == nets[1].keys() and all(torch.equal(nets[0][k], nets[1][k]) for k in nets[0])
    assert all(torch.isfinite(v).all() for v in nets[0].values())


def test_the_defaults_keep_the_sum():
    assert TrainConfig().learner.safe_backup == "sum" and not TrainConfig().learner.constant_trials
