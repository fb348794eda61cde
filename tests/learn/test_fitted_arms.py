"""The fitted learner's arms beside its default form: a head per torque pair (`fit_net: heads`, DQN's
form), n-step targets over holds, epsilon's schedule over a share of the run, and a schedule without
random-action trials. Each is checked against what it must equal or do, on tiny budgets."""

import dataclasses

import numpy as np
import pytest
import torch

from pmrobot.learn.build import load_learner
from pmrobot.learn.config import ConfigError, TrainConfig, parse_config
from pmrobot.learn.fitted import FittedLearner
from pmrobot.learn.learner_config import LearnerConfig
from pmrobot.learn.training import schedule, train
from tests.paths import ROOT

PAPER = str(ROOT / "worlds" / "paper.yaml")
FITTED = LearnerConfig(kind="fitted", fit_every=2, fit_batches=20, fit_batch_size=32, fit_hidden=16)
STATES = 5


def learner(cfg: LearnerConfig = FITTED) -> FittedLearner:
    return FittedLearner(cfg, 0.004, np.zeros(STATES), np.ones(STATES), 3, (0,))


def _twins(shared: bool) -> tuple[FittedLearner, FittedLearner]:
    """A pair-input net of one hidden layer of H units and a heads net built to be the same function:
    its hidden layer is C blocks of H, block c the pair-input layer with candidate c's action inputs
    folded into the bias, and head c reads block c with the pair-input output weights."""
    hidden = 6
    pair = learner(dataclasses.replace(FITTED, fit_layers=1, fit_hidden=hidden, fit_shared=shared))
    gen = torch.Generator().manual_seed(4)
    for w, b in pair.net.layers(0):
        torch.nn.init.normal_(w, std=0.8, generator=gen)
        torch.nn.init.normal_(b, std=0.5, generator=gen)
    pair.net.restandardise(0, torch.tensor([1.0, -3.0, 20.0]), torch.tensor([2.0, 0.5, 7.0]))
    pair.load_net(pair.net.parameters(0))
    c = len(pair.grid)
    heads = learner(dataclasses.replace(FITTED, fit_layers=1, fit_hidden=hidden * c, fit_shared=shared, fit_net="heads"))
    (w0, b0), (w1, b1) = [(w.detach(), b.detach()) for w, b in pair.net.layers(0)]
    grid = torch.from_numpy(pair.action_inputs(pair.grid))  # (C, 2)
    groups, per_group = w1.shape[0], w1.shape[1]
    (hw0, hb0), (hw1, hb1) = heads.net.layers(0)
    with torch.no_grad():
        hw1.zero_()
        for k in range(c):
            block = slice(k * hidden, (k + 1) * hidden)
            hw0[:, block, :] = w0[:, :, :STATES]
            hb0[:, block] = b0 + (w0[:, :, STATES:] @ grid[k])
            for i in range(per_group):  # output unit i * C + k of a group: objective i's head of pair k
                hw1[:, i * c + k, block] = w1[:, i, :]
                hb1[:, i * c + k] = b1[:, i]
    heads.net.out_mean[0], heads.net.out_std[0] = pair.net.out_mean[0].clone(), pair.net.out_std[0].clone()
    heads.load_net(heads.net.parameters(0))
    assert groups == (1 if shared else 3)
    return pair, heads


@pytest.mark.parametrize("shared", [True, False])
def test_heads_built_to_be_the_pair_input_function_give_its_grid_values_argmax_and_targets(shared):
    pair, heads = _twins(shared)
    rng = np.random.default_rng(0)
    states = rng.normal(size=(6, STATES)).astype(np.float32)
    q_pair = np.stack([pair.q_grid(s[None])[0] for s in states])
    q_heads = np.stack([heads.q_grid(s[None])[0] for s in states])
    np.testing.assert_allclose(q_heads, q_pair, rtol=1e-4, atol=1e-4)
    assert (q_heads.argmax(-1) == q_pair.argmax(-1)).all()
    assert q_pair.std(-1).min() > 1e-2, "the candidates' values differ, so the argmax is a real check"
    for fl in (pair, heads):
        for i in range(200):
            a = pair.action_inputs(pair.grid[i % len(pair.grid)])
            fl.stores[0].push(states=rng.normal(size=STATES) if fl is pair else pair.stores[0].filled("states")[i], actions=a,
                              returns=np.array([i, -i, 0.5 * i]) / 50, next_states=states[i % 6], reach=np.zeros(3) if i % 9 == 0 else np.full(3, 0.7), masks=np.ones(3))
    with torch.no_grad():
        torch.testing.assert_close(heads.targets(0), pair.targets(0), rtol=1e-4, atol=1e-4)
        # the output a refit moves: the stored pair's own head, in the standardised units
        x = torch.from_numpy(pair.stores[0].filled("states"))
        a = pair.stores[0].filled("actions")
        p = torch.from_numpy(heads.pair_indices(a))
        moved = heads.net.fit_outputs(0, x, p)
        want = pair.net.fit_outputs(0, torch.cat([x, torch.from_numpy(a)], 1), None)
    torch.testing.assert_close(moved, want, rtol=1e-4, atol=1e-4)
    assert np.array_equal(heads.pair_indices(pair.action_inputs(pair.grid)), np.arange(len(pair.grid)))


@pytest.mark.parametrize("shared", [True, False])
def test_restandardising_the_heads_leaves_their_values_alone(shared):
    fl = learner(dataclasses.replace(FITTED, fit_shared=shared, fit_net="heads"))
    torch.nn.init.normal_(fl.net.layers(0)[-1][0], generator=torch.Generator().manual_seed(1))
    x = torch.randn(10, STATES, generator=torch.Generator().manual_seed(0))
    before = fl.net.values(0, x).detach()
    assert before.shape == (10, 3, len(fl.grid))
    fl.net.restandardise(0, torch.tensor([3.0, -20.0, 0.5]), torch.tensor([0.1, 7.0, 2.0]))
    torch.testing.assert_close(fl.net.values(0, x).detach(), before, rtol=1e-5, atol=1e-5)


def test_a_heads_refit_fits_each_pairs_target_and_random_trials_draw_grid_pairs():
    cfg = dataclasses.replace(FITTED, fit_net="heads", fit_iterations=1, fit_batches=800, fit_batch_size=64, fit_hidden=64, fit_lr=0.01)
    fl = learner(cfg)
    rng = np.random.default_rng(0)
    xs = rng.uniform(-1, 1, size=(2000, STATES)).astype(np.float32)
    pairs = rng.integers(0, len(fl.grid), size=2000)
    a = fl.action_inputs(fl.grid[pairs])
    truth = np.stack([xs[:, 0] + a[:, 0], 10 * a[:, 1], -xs[:, 1] * a[:, 0]], 1)
    for x, u, y in zip(xs, a, truth):
        fl.stores[0].push(states=x, actions=u, returns=y, next_states=x, reach=np.zeros(3), masks=np.ones(3))
    fl.refit(0, cfg.fit_lr)
    q = fl.net.values(0, torch.from_numpy(xs)).detach().numpy()[np.arange(2000), :, pairs]  # (rows, objectives)
    after = (q - truth).std(0) / truth.std(0)
    assert np.all(after < 0.3), after
    fl.set_schedule(1, 10)
    grid = {tuple(p) for p in fl.grid}
    assert {tuple(fl.random_action()) for _ in range(500)} == grid


def test_n_step_targets_chain_holds_and_an_episode_end_stores_the_rest():
    cfg = dataclasses.replace(FITTED, action_hold=2, gamma=0.5, n_step=3)
    fl = learner(cfg)
    s = [np.full((1, STATES), float(i), dtype=np.float32) for i in range(12)]
    u, mask = np.array([[0.004, -0.004]]), np.ones((1, 3), np.float32)
    r = np.array([[1.0, 2.0, 4.0]])
    for t in range(9):  # holds: steps 0-1, 2-3, 4-5, 6-7, and step 8 ends the episode (terminal)
        fl.step(s[t], u, r, s[t + 1], terminal=np.array([t == 8]), mask=mask)
    store = fl.stores[0]
    hold = 1 + 0.5  # one hold's discounted rewards
    assert len(store) == 5
    starts = store.filled("states")[:, 0].tolist()
    assert starts == [0, 2, 4, 6, 8]
    # the first spans three holds: R = h + 0.25 h + 0.0625 h, bootstrapping from step 6 with 0.5^6
    np.testing.assert_allclose(store.filled("returns")[0], r[0] * hold * (1 + 0.25 + 0.0625))
    np.testing.assert_allclose(store.filled("reach")[0], [0.5**6] * 3)
    assert store.filled("next_states")[0, 0] == 6 and store.filled("next_states")[1, 0] == 8
    # the episode's end: the holds still pending are stored with what is left, and the terminal one stops the chain
    np.testing.assert_allclose(store.filled("returns")[2], r[0] * (hold + 0.25 * hold + 0.0625 * 1.0))
    np.testing.assert_allclose(store.filled("reach")[2:], 0.0)
    np.testing.assert_allclose(store.filled("returns")[4], r[0])
    assert store.filled("next_states")[2:, 0].tolist() == [9, 9, 9]
    one = learner(dataclasses.replace(cfg, n_step=1))
    for t in range(9):
        one.step(s[t], u, r, s[t + 1], terminal=np.array([t == 8]), mask=mask)
    np.testing.assert_allclose(one.stores[0].filled("returns")[0], r[0] * hold)


def test_epsilon_falls_over_its_share_of_the_trials_then_stays():
    fl = learner(dataclasses.replace(FITTED, epsilon_start=1.0, epsilon_end=0.05, epsilon_fraction=0.3, fit_every=10**6))
    seen = []
    for trial in range(11):
        fl.set_schedule(trial, 11)
        seen.append(float(fl._epsilon[0]))
    assert seen[0] == 1.0 and seen[3] == pytest.approx(0.05) and seen[10] == pytest.approx(0.05)
    assert seen[1] == pytest.approx(1.0 - 0.95 / 3) and seen[4:] == [seen[3]] * 7


def test_without_random_trials_every_trial_is_a_behaviours_own():
    assert [schedule(t, False) for t in range(6)] == [(0, False), (1, False), (2, False)] * 2
    assert [schedule(t)[1] for t in range(6)] == [False] * 3 + [True] * 3


def test_the_arms_options_are_checked():
    with pytest.raises(ConfigError) as err:
        parse_config("learner:\n  kind: fitted\n  fit_net: head\n  epsilon_fraction: 0\n  n_step: 3\n  safe_backup: maximin\n")
    text = str(err.value)
    for said in ("'head' is not one of pair_input, heads", "learner.epsilon_fraction", "n-step targets of the fitted learner need learner.safe_backup sum"):
        assert said in text, said


def test_a_heads_run_with_n_step_targets_trains_deterministically_and_opens_again(tmp_path):
    tiny = TrainConfig(trials=7, eval_every=3, checkpoint_every=2,
                       learner=dataclasses.replace(FITTED, fit_net="heads", n_step=3, random_trials=False, epsilon_start=1.0, epsilon_fraction=0.5))
    run = train(PAPER, tiny, tmp_path / "a")
    assert (run / "metrics.csv").read_text() == (train(PAPER, tiny, tmp_path / "b") / "metrics.csv").read_text()
    from pmrobot.learn.rollouts import run_episode
    from pmrobot.learn.runfolder import read_csv

    assert [r["random"] for r in read_csv(run / "metrics.csv")] == ["0"] * 7, "no random-action trial"

    _, env, opened = load_learner(run)
    assert opened.net.heads == 25
    last = {r["behaviour"]: r for r in read_csv(run / "evals.csv") if r["trial"] == "7"}
    for b, name in enumerate(("energy", "hasty", "safe")):
        assert run_episode(env, opened, b, "greedy").steps == int(last[name]["steps"])
