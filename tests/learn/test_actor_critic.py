"""The vector actor-critic (`learner.kind: actor_critic`): its targets are GAE's on-policy and V-trace's
off it, it samples its policy and acts greedily on its argmax, only the heads that learn move, and its
runs are deterministic, resume exactly and open for evaluation."""

import dataclasses

import numpy as np
import pytest
import torch

from pmrobot.learn.actor_critic import VectorActorCritic
from pmrobot.learn.build import load_learner
from pmrobot.learn.config import ConfigError, TrainConfig, parse_config
from pmrobot.learn.learner_config import LearnerConfig
from pmrobot.learn.training import train
from tests.paths import ROOT

PAPER = str(ROOT / "worlds" / "paper.yaml")
AC = LearnerConfig(kind="actor_critic", random_trials=False, gamma=0.9, ac_hidden=16, ac_rollout=300, ac_epochs=2, ac_batch_size=64)
TINY = TrainConfig(trials=12, eval_every=4, checkpoint_every=3, learner=AC)
STATES = 4


def learner(cfg: LearnerConfig = AC) -> VectorActorCritic:
    return VectorActorCritic(cfg, 0.004, np.zeros(STATES), np.ones(STATES), 3, (0,))


def rollout(rng, steps: int = 40, ends=(14, 39), behaviour_logp=None) -> dict:
    states = rng.normal(size=(steps + 1, STATES)).astype(np.float32)
    last = np.zeros(steps, dtype=bool)
    last[list(ends)] = True
    terminal = np.zeros(steps, dtype=bool)
    terminal[ends[-1]] = True  # the first episode is cut off by the time limit: it bootstraps
    return {
        "states": torch.from_numpy(states[:-1]), "next_states": torch.from_numpy(states[1:]),
        "actions": torch.from_numpy(rng.integers(0, 25, size=steps)), "rewards": torch.from_numpy(rng.normal(size=(steps, 3)).astype(np.float32)),
        "terminal": torch.from_numpy(terminal), "last": torch.from_numpy(last),
        "logp": torch.zeros(steps) if behaviour_logp is None else behaviour_logp,
    }


def gae(rewards, values, ahead, last, gamma, lam):
    """The textbook GAE return, episode by episode, from the end."""
    out, adv = np.zeros_like(rewards), 0.0
    for t in range(len(rewards) - 1, -1, -1):
        if last[t]:
            adv = 0.0
        adv = rewards[t] + gamma * ahead[t] - values[t] + gamma * lam * adv
        out[t] = adv + values[t]
    return out


def test_the_behaviours_own_target_is_gaes_return_and_another_objectives_is_v_trace():
    ac, rng = learner(), np.random.default_rng(0)
    rows = rollout(rng)
    with torch.no_grad():
        generator = torch.Generator().manual_seed(1)
        for p in ac.net.modules[0].parameters():  # values that are not zero, so that the bootstrap counts
            p.normal_(0.0, 0.5, generator=generator)
        values = ac.net.values(0, rows["states"]).double().numpy()
        ahead = ac.net.values(0, rows["next_states"]).double().numpy() * (~rows["terminal"]).numpy()[:, None]
        logp = [ac.net.log_policy(0, j, rows["states"]).gather(1, rows["actions"].view(-1, 1)).squeeze(1) for j in range(3)]
    rows["logp"] = logp[1].float()  # behaviour 1 drove, and its policy is the one that chose
    targets, advantages = ac.targets(0, 1, rows)
    last = rows["last"].numpy()
    own = gae(rows["rewards"][:, 1].double().numpy(), values[:, 1], ahead[:, 1], last, 0.9, 0.95)
    np.testing.assert_allclose(targets[:, 1].numpy(), own, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(advantages.numpy(), own - values[:, 1], rtol=1e-5, atol=1e-5)
    # Objective 0's head learns the value of behaviour 0 from behaviour 1's actions: V-trace with
    # rho = c = min(1, pi_0 / pi_1), written out from its definition, step by step.
    ratio = np.minimum(1.0, np.exp(logp[0].double().numpy() - logp[1].double().numpy()))
    assert ratio.min() < 0.99  # the policies differ: the correction is exercised
    r0 = rows["rewards"][:, 0].double().numpy()
    for s in range(len(r0)):
        v, trace = values[s, 0], 1.0
        for t in range(s, len(r0)):
            v += 0.9 ** (t - s) * trace * ratio[t] * (r0[t] + 0.9 * ahead[t, 0] - values[t, 0])
            trace *= 0.95 * ratio[t]
            if last[t]:
                break
        assert targets[s, 0].item() == pytest.approx(v, abs=1e-5)


def test_learning_samples_the_policy_and_greedy_takes_its_argmax():
    ac = learner()
    logp = np.log(np.full((3, 25), 1e-6))
    logp[2, 7], logp[2, 3] = np.log(0.75), np.log(0.25)
    picks = [int(np.flatnonzero((ac.grid == ac.act(logp, 2, 0.0, 0, learning=True)).all(axis=1))[0]) for _ in range(4000)]
    assert set(picks) <= {3, 7} and np.mean(np.array(picks) == 7) == pytest.approx(0.75, abs=0.03)
    assert np.array_equal(ac.act(logp, 2, 0.0, 0, learning=False), ac.grid[7])


@pytest.mark.parametrize("critic", ["per_objective", "shared"])
def test_an_update_moves_its_behaviours_actor_and_only_the_heads_that_learn(critic):
    cfg = dataclasses.replace(AC, cross_criticism=False, ac_critic=critic)
    ac, rng = learner(cfg), np.random.default_rng(2)
    before = ac.net.parameters(0)
    rows = rollout(rng, steps=64, ends=(63,))
    ac._rollouts[0][1] = [tuple(v[i].numpy() if v[i].dim() else v[i].item() for v in (rows[k] for k in ("states", "actions", "logp", "rewards", "next_states", "terminal", "last")))
                          for i in range(64)]
    ac.update(0, 1)
    after = ac.net.parameters(0)
    moved = {k for k in before if not torch.equal(before[k], after[k])}
    assert any(k.startswith("ac.actor1.") for k in moved) and not any(k.startswith(("ac.actor0.", "ac.actor2.")) for k in moved)
    if critic == "per_objective":  # without cross-criticism only behaviour 1's objective learns from its steps
        assert any(k.startswith("ac.critic1.") for k in moved) and not any(k.startswith(("ac.critic0.", "ac.critic2.")) for k in moved)
    else:
        assert any(k.startswith("ac.critic.") for k in moved)
    assert ac._rollouts[0][1] == [] and ac.updates[0] == [0, 1, 0]


def test_actor_critic_runs_are_deterministic_resume_exactly_and_open_for_evaluation(tmp_path, capsys):
    whole = train(PAPER, TINY, tmp_path / "whole")
    again = train(PAPER, TINY, tmp_path / "again")
    assert (whole / "metrics.csv").read_text() == (again / "metrics.csv").read_text()
    part = train(PAPER, TINY, tmp_path / "part", stop_after=5)  # the checkpoint holds a rollout not yet learnt from
    state = torch.load(part / "checkpoint.pt", weights_only=True)["learner"]
    assert state["rollouts"] and sum(state["updates"]) >= 1
    train(None, None, part, resume=True)
    for name in ("metrics.csv", "evals.csv"):
        assert (whole / name).read_text() == (part / name).read_text(), name
    a, b = torch.load(whole / "model.pt", weights_only=True)["net"], torch.load(part / "model.pt", weights_only=True)["net"]
    assert set(a) == set(b) and all(torch.equal(a[k], b[k]) for k in a)
    from pmrobot.learn.rollouts import run_episode
    from pmrobot.learn.runfolder import read_csv

    _, env, opened = load_learner(whole)
    last = {r["behaviour"]: r for r in read_csv(whole / "evals.csv") if r["trial"] == "12"}
    for b, name in enumerate(("energy", "hasty", "safe")):
        assert run_episode(env, opened, b, "greedy").steps == int(last[name]["steps"])
    # A behaviour's name drives it as evaluate does; a selector that weighs behaviours is refused in one line.
    from pmrobot import load_policy
    from pmrobot.learn.rollouts import run_policy
    from pmrobot.learn.runfolder import RunFileError

    assert run_policy(env, load_policy(whole, "safe")).steps == int(last["safe"]["steps"])
    with pytest.raises(RunFileError, match="has policies, not values"):
        load_policy(whole, (1.0, 1.0, 1.0))
    from pmrobot.cli.main import main

    capsys.readouterr()
    assert main(["evaluate", str(whole), "--weights", "1,1,1", "--no-figures"]) == 1
    err = capsys.readouterr().err.strip()
    assert "has policies, not values" in err and "\n" not in err


def test_config_keys_of_the_actor_critic_are_checked():
    with pytest.raises(ConfigError) as err:
        parse_config("learner:\n  kind: actor_critic\n  ac_critic: one\n  ac_rollout: 0\n  ac_clip: 1.5\n  constant_trials: true\n")
    text = str(err.value)
    for said in ("'one' is not one of per_objective, shared", "learner.ac_rollout", "learner.ac_clip",
                 "learner.kind actor_critic learns on-policy: set random_trials: false", "set constant_trials: false"):
        assert said in text, said
    assert parse_config("learner:\n  kind: actor_critic\n  random_trials: false\n").learner.kind == "actor_critic"
