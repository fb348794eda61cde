"""The fitted learner (learner.kind: fitted): its store, its net's units, the acting copy against the
net, the grid max against a plain loop, the hold's transitions, a refit that fits, and runs that are
deterministic, resume exactly, keep their store within its bound and open again for evaluation."""

import dataclasses

import numpy as np
import pytest
import torch

from pmrobot.learn.build import load_learner
from pmrobot.learn.config import ConfigError, TrainConfig, parse_config
from pmrobot.learn.fitted import FittedLearner, TransitionStore
from pmrobot.learn.learner_config import LearnerConfig
from pmrobot.learn.runfolder import TrainingRefused
from pmrobot.learn.training import train, train_seeds
from tests.paths import ROOT

PAPER = str(ROOT / "worlds" / "paper.yaml")
FITTED = LearnerConfig(kind="fitted", fit_every=2, fit_batches=20, fit_batch_size=32, fit_hidden=16)
TINY = TrainConfig(trials=7, eval_every=3, checkpoint_every=2, learner=FITTED)
STATES = 5


def learner(cfg: LearnerConfig = FITTED, seeds=(0,)) -> FittedLearner:
    return FittedLearner(cfg, 0.004, np.zeros(STATES), np.ones(STATES), 3, seeds)


def row(i: float, terminal: bool = False) -> dict:
    return {"states": np.full(STATES, i), "actions": np.array([i, -i]), "returns": np.array([i, 2 * i, 3 * i]), "next_states": np.full(STATES, i + 1),
            "reach": np.zeros(3) if terminal else np.full(3, 0.9), "masks": np.ones(3)}


def test_the_store_grows_then_overwrites_the_oldest_and_survives_its_state_dict():
    store = TransitionStore(3000, STATES, 3)
    for i in range(3500):
        store.push(**row(i))
    assert len(store) == 3000 and store.count == 3500
    assert store.filled("states")[0, 0] == 3000 and store.filled("states")[499, 0] == 3499 and store.filled("states")[500, 0] == 500
    again = TransitionStore(3000, STATES, 3)
    again.load_state_dict(store.state_dict())
    for name in store.arrays:
        assert np.array_equal(again.filled(name), store.filled(name))
    again.push(**row(-1))
    assert again.filled("states")[500, 0] == -1, "the next push overwrites the oldest, as it would have"


@pytest.mark.parametrize("shared", [True, False])
def test_restandardising_the_outputs_leaves_the_values_alone(shared):
    fl = learner(dataclasses.replace(FITTED, fit_shared=shared))
    torch.nn.init.normal_(fl.net.layers(0)[-1][0], generator=torch.Generator().manual_seed(1))  # not the zeros it starts from
    x = torch.randn(10, STATES + 2, generator=torch.Generator().manual_seed(0))
    before = fl.net.values(0, x).detach()
    fl.net.restandardise(0, torch.tensor([3.0, -20.0, 0.5]), torch.tensor([0.1, 7.0, 2.0]))
    torch.testing.assert_close(fl.net.values(0, x).detach(), before, rtol=1e-5, atol=1e-5)
    assert torch.equal(fl.net.out_std[0], torch.tensor([0.1, 7.0, 2.0]))


@pytest.mark.parametrize("shared", [True, False])
def test_acting_and_the_targets_grid_max_equal_the_net_on_every_candidate(shared):
    fl = learner(dataclasses.replace(FITTED, fit_layers=3, fit_shared=shared))
    torch.nn.init.normal_(fl.net.layers(0)[-1][0], generator=torch.Generator().manual_seed(1))
    fl.net.restandardise(0, torch.tensor([1.0, 2.0, 3.0]), torch.tensor([2.0, 0.5, 4.0]))
    fl.load_net(fl.net.parameters(0))  # the acting copy follows the net
    states = np.random.default_rng(1).normal(size=(4, STATES)).astype(np.float32)
    grid = torch.from_numpy(fl.action_inputs(fl.grid))
    brute = torch.stack([fl.net.values(0, torch.cat([torch.from_numpy(s).expand(len(grid), -1), grid], 1)).detach().T for s in states])  # (4, 3, C)
    acting = np.stack([fl.q_grid(s[None])[0] for s in states])
    np.testing.assert_allclose(acting, brute.numpy(), rtol=1e-5, atol=1e-5)
    with torch.no_grad():
        best = fl._best_next(0, torch.from_numpy(states))
        logistic = fl._best_next(0, torch.from_numpy(states), logistic=True)
    torch.testing.assert_close(best, brute.amax(-1), rtol=1e-5, atol=1e-5)
    torch.testing.assert_close(logistic, brute.amax(-1), rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("shared", [True, False])
def test_a_transitions_target_is_the_same_whether_the_whole_store_or_the_drawn_rows_are_computed(shared):
    """fit_targets: drawn computes the targets of the rows drawn only (by the logistic form of the
    same net); each row's target is the one the whole store's computation gives it, for the same net."""
    fl = learner(dataclasses.replace(FITTED, fit_shared=shared, fit_layers=2))
    for w, _ in fl.net.layers(0):
        torch.nn.init.normal_(w, std=0.7, generator=torch.Generator().manual_seed(3))
    fl.net.restandardise(0, torch.tensor([1.0, -2.0, 30.0]), torch.tensor([2.0, 0.5, 40.0]))
    rng = np.random.default_rng(2)
    for i in range(300):
        fl.stores[0].push(states=rng.normal(size=STATES), actions=rng.uniform(-1, 1, 2), returns=rng.normal(size=3), next_states=rng.normal(size=STATES),
                          reach=np.zeros(3) if i % 7 == 0 else np.full(3, 0.73), masks=np.ones(3))
    rows = torch.from_numpy(np.unique(rng.integers(0, 300, size=120)))
    with torch.no_grad():
        whole, drawn = fl.targets(0), fl.targets(0, rows)
    torch.testing.assert_close(drawn, whole[rows], rtol=1e-5, atol=1e-4)
    assert not torch.allclose(whole[rows], whole[rows].mean(0)), "the targets differ from row to row"


def test_a_hold_is_one_transition_of_its_discounted_rewards_and_an_episode_end_cuts_it_short():
    cfg = dataclasses.replace(FITTED, action_hold=3, gamma=0.5)
    fl = learner(cfg)
    s = [np.full((1, STATES), float(i), dtype=np.float32) for i in range(6)]
    u = np.array([[0.004, -0.004]])
    mask, no = np.ones((1, 3), np.float32), np.zeros(1, bool)
    r = np.array([[1.0, 2.0, 4.0]])
    chooses = []
    for t in range(5):
        fl.step(s[t], u, r, s[t + 1], terminal=np.array([t == 4]), mask=mask)
        chooses.append(not fl.holding(0))
    store = fl.stores[0]
    assert chooses == [False, False, True, False, True]
    assert len(store) == 2
    np.testing.assert_allclose(store.filled("returns")[0], r[0] * (1 + 0.5 + 0.25))
    np.testing.assert_allclose(store.filled("reach")[0], [0.125] * 3)
    assert store.filled("states")[0, 0] == 0 and store.filled("next_states")[0, 0] == 3
    np.testing.assert_allclose(store.filled("actions")[0], [-1.0, 1.0])  # (left, right) over the bound
    np.testing.assert_allclose(store.filled("returns")[1], r[0] * 1.5)  # steps 3 and 4: the episode ended
    np.testing.assert_allclose(store.filled("reach")[1], 0.0)  # terminal: no bootstrap
    fl.step(s[0], u, r, s[1], terminal=no, mask=np.zeros((1, 3), np.float32))
    fl.step(s[1], u, r, s[2], terminal=no, mask=np.zeros((1, 3), np.float32), ended=np.array([True]))
    assert len(store) == 2 and not fl.holding(0), "greedy episodes hold too, and store nothing"


@pytest.mark.parametrize("loss,targets", [("mse", "store"), ("huber", "store"), ("mse", "drawn"), ("mse", "pool")])
def test_a_refit_fits_the_targets_it_is_given(loss, targets):
    """Terminal transitions: the targets are the rewards themselves, one per objective and of very
    different scales; after a refit every component is near its own (a refit that does not fit fails)."""
    cfg = dataclasses.replace(FITTED, fit_iterations=1, fit_batches=600, fit_batch_size=64, fit_hidden=32, fit_lr=0.01, fit_loss=loss, fit_targets=targets, fit_target_pool=256)
    fl = learner(cfg)
    rng = np.random.default_rng(0)
    xs = rng.uniform(-1, 1, size=(400, STATES)).astype(np.float32)
    truth = np.stack([xs[:, 0], 100 * xs[:, 1], -0.01 * xs[:, 0] * xs[:, 2]], 1)
    for x, y in zip(xs, truth):
        fl.stores[0].push(states=x, actions=np.zeros(2), returns=y, next_states=x, reach=np.zeros(3), masks=np.ones(3))
    inputs = torch.from_numpy(np.concatenate([xs, np.zeros((400, 2), np.float32)], 1))
    assert np.all(fl.net.values(0, inputs).detach().numpy() == 0), "every Q is 0 before the first refit"
    fl.refit(0, cfg.fit_lr)
    after = (fl.net.values(0, inputs).detach().numpy() - truth).std(0) / truth.std(0)
    assert np.all(after < 0.25), after
    assert np.all(np.isfinite(fl.take_td_error(0))) and np.all(np.isnan(fl.take_td_error(0)))


def test_a_component_masked_out_is_not_fitted():
    fl = learner(dataclasses.replace(FITTED, fit_iterations=1, fit_batches=50))
    for i in range(100):
        fl.stores[0].push(**{**row(i / 100, terminal=True), "masks": np.array([1.0, 0.0, 1.0])})
    last = fl.net.layers(0)[-1][0]  # (groups 1, objectives, hidden)
    before = last.detach().clone()
    fl.refit(0, 0.01)
    assert torch.equal(last.detach()[0, 1], before[0, 1]) and not torch.equal(last.detach()[0, 0], before[0, 0])


@pytest.mark.parametrize("targets", ["store", "drawn", "pool"])
def test_fitted_runs_are_deterministic_resume_exactly_and_open_for_evaluation(tmp_path, targets):
    tiny = dataclasses.replace(TINY, learner=dataclasses.replace(FITTED, fit_targets=targets, fit_target_pool=256))
    whole = train(PAPER, tiny, tmp_path / "whole")
    again = train(PAPER, tiny, tmp_path / "again")
    assert (whole / "metrics.csv").read_text() == (again / "metrics.csv").read_text()
    part = train(PAPER, tiny, tmp_path / "part", stop_after=3)  # a refit falls due as the resumed run starts
    state = torch.load(part / "checkpoint.pt", weights_only=True)["learner"]
    assert state["store"]["count"] > 0 and len(state["store"]["states"]) == state["store"]["count"]
    train(None, None, part, resume=True)
    for name in ("metrics.csv", "evals.csv"):
        assert (whole / name).read_text() == (part / name).read_text(), name
    a, b = torch.load(whole / "model.pt", weights_only=True)["net"], torch.load(part / "model.pt", weights_only=True)["net"]
    assert set(a) == set(b) and all(torch.equal(a[k], b[k]) for k in a)
    # The saved model opens as the net that trained: its greedy evaluation equals the last one of training.
    from pmrobot.learn.rollouts import run_episode
    from pmrobot.learn.runfolder import read_csv

    _, env, opened = load_learner(whole)
    last = {r["behaviour"]: r for r in read_csv(whole / "evals.csv") if r["trial"] == "7"}
    for b, name in enumerate(("energy", "hasty", "safe")):
        assert run_episode(env, opened, b, "greedy").steps == int(last[name]["steps"])
    # ... and as a policy for anyone's loop it holds its choices as training did.
    from pmrobot import load_policy
    from pmrobot.learn.rollouts import run_policy

    policy = load_policy(whole, "hasty")
    ep = run_policy(env, policy, record=True)
    greedy = run_episode(env, opened, 1, "greedy", record=True)
    assert np.array_equal(ep.trajectory["x"], greedy.trajectory["x"])
    assert np.array_equal(ep.trajectory["u_r"], greedy.trajectory["u_r"])


def test_seeds_side_by_side_equal_seeds_alone(tmp_path):
    cfgs = [dataclasses.replace(TINY, seed=s) for s in (3, 4)]
    together = train_seeds(PAPER, cfgs, [tmp_path / f"t{c.seed}" for c in cfgs])
    for cfg, run in zip(cfgs, together):
        alone = train(PAPER, cfg, tmp_path / f"a{cfg.seed}")
        assert (alone / "metrics.csv").read_text() == (run / "metrics.csv").read_text()


def test_the_fitted_learner_differs_from_the_online_one(tmp_path):
    online = train(PAPER, dataclasses.replace(TINY, learner=LearnerConfig()), tmp_path / "online")
    fitted = train(PAPER, TINY, tmp_path / "fitted")
    assert (online / "metrics.csv").read_text() != (fitted / "metrics.csv").read_text()


def test_config_keys_of_the_fitted_learner_are_checked():
    with pytest.raises(ConfigError) as err:
        parse_config("learner:\n  kind: fited\n  fit_loss: l1\n  action_hold: 0\n  store_capacity: 100000000\n  fit_iterations: 1000\n  fit_batches: 1000\n")
    text = str(err.value)
    for said in ("'fited' is not one of online, fitted, actor_critic; did you mean 'fitted'?", "'l1' is not one of mse, huber", "learner.action_hold", "learner.store_capacity", "fit_iterations x fit_batches"):
        assert said in text, said
    assert parse_config("learner:\n  kind: fitted\n  fit_loss: huber\n").learner.fit_loss == "huber"
    with pytest.raises(ConfigError, match="'al' is not one of store, drawn, pool"):
        parse_config("learner:\n  kind: fitted\n  fit_targets: al\n")


def test_stores_that_could_outgrow_memory_are_refused_before_anything_is_allocated(tmp_path):
    big = dataclasses.replace(TINY, learner=dataclasses.replace(FITTED, store_capacity=5_000_000))
    cfgs = [dataclasses.replace(big, seed=s) for s in range(12)]
    with pytest.raises(TrainingRefused, match=r"store_capacity 5,000,000 x 12 seed\(s\) could take .* GiB, past the limit of 8 GiB"):
        train_seeds(PAPER, cfgs, [tmp_path / f"s{s}" for s in range(12)])
    assert not any((tmp_path / f"s{s}").exists() for s in range(12))


def test_one_network_per_objective_keeps_the_objectives_apart():
    """fit_shared false: a refit on transitions where only energy learns moves no weight of the others' networks."""
    fl = learner(dataclasses.replace(FITTED, fit_shared=False, fit_iterations=1, fit_batches=30))
    for i in range(100):
        fl.stores[0].push(**{**row(i / 100, terminal=True), "masks": np.array([1.0, 0.0, 0.0])})
    before = [(w.detach().clone(), b.detach().clone()) for w, b in fl.net.layers(0)]
    fl.refit(0, 0.01)
    for (w0, b0), (w, b) in zip(before, fl.net.layers(0)):
        assert torch.equal(w0[1:], w.detach()[1:]) and torch.equal(b0[1:], b.detach()[1:])
        assert not torch.equal(w0[0], w.detach()[0])


@pytest.mark.expensive
def test_a_short_fitted_run_beats_the_best_constant_on_energy(tmp_path):
    """A learning check that can fail: 300 trials of train/learned.yaml on the paper world (ten refits;
    about 35 s), seed 0. The energy behaviour must use at least 2 % less energy than the best constant
    torque pair on its controller, the best policy that needs no learning (the paper's online learner
    does not beat it even in 1000 trials). At this budget seeds 0, 1 and 2 beat it by 7.5, 8.1 and 6.1 %;
    hasty and safe do not (their 1000-trial figures are in docs/results.md)."""
    from pmrobot.experiments.evaluation.run import evaluate_run
    from pmrobot.learn.config import load_config

    cfg = dataclasses.replace(load_config(ROOT / "train" / "learned.yaml"), trials=300, eval_every=0, seed=0)
    result = evaluate_run(train(PAPER, cfg, tmp_path / "run"), figures=False)
    assert result["orderings"]["energy_beats_best_constant_by_margin"], result["learning_margins"]
    assert result["behaviours"]["energy"]["reached"]


def test_the_step_size_falls_over_the_run_and_refits_fall_due_every_fit_every_trials(monkeypatch):
    fl = learner(dataclasses.replace(FITTED, fit_every=3, fit_lr=0.01, fit_lr_final_factor=0.1))
    fl.stores[0].push(**row(0.5))
    seen = []
    monkeypatch.setattr(fl, "refit", lambda seed, lr: seen.append((seed, round(lr, 6))))
    for trial in range(10):
        fl.set_schedule(trial, 10)
    assert seen == [(0, round(0.01 * (1 - 0.9 * 3 / 9), 6)), (0, round(0.01 * (1 - 0.9 * 6 / 9), 6)), (0, round(0.01 * (1 - 0.9 * 9 / 9), 6))]
    assert fl._epsilon[0] == pytest.approx(FITTED.epsilon_end)


def test_random_segments_hold_a_grid_pair_for_a_geometric_number_of_choices_and_restart_with_each_trial():
    cfg = dataclasses.replace(FITTED, random_segment=6.0)
    a, b = learner(cfg), learner(cfg)
    a.set_schedule(1, 10)
    choices = [tuple(a.random_action()) for _ in range(3000)]
    grid = {tuple(p) for p in a.grid}
    assert set(choices) <= grid and len(set(choices)) == len(grid)  # grid pairs, every one of them
    runs, length = [], 1
    for previous, this in zip(choices, choices[1:]):
        if this == previous:
            length += 1
        else:
            runs.append(length)
            length = 1
    # A new segment draws the same pair 1 time in 25, so the runs of equal pairs are a little longer than 6.
    assert 5.5 < np.mean(runs) < 7.5
    b.set_schedule(1, 10)
    assert [tuple(b.random_action()) for _ in range(3000)] == choices  # deterministic
    a.set_schedule(2, 10)
    assert a._segment_left[0] == 0  # the next trial's first choice draws a new segment
    plain = learner()
    u = plain.random_action()
    assert tuple(u) not in grid and np.all(np.abs(u) <= 0.004)  # 0: uniform over the box, the paper's
    with pytest.raises(ConfigError, match="random_segment"):
        parse_config("learner: {random_segment: 0.5}")
