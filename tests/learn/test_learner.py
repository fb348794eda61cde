"""The vector Q-net: the batched grid equals a plain per-objective loop, the hand-written TD step
equals an autograd SGD step, seeds side by side equal seeds alone, and the learner's rules."""

import numpy as np
import pytest
import torch

from pmrobot.learn.learner import Learner
from pmrobot.learn.learner_config import LearnerConfig
from pmrobot.learn.qnet import VectorQNet


def reference_q(params: dict, state: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
    """The paper's eqs. 2-4 written plainly: 16 inputs, one network per objective."""
    x = torch.cat([state, action])
    out = []
    for k in range(params["w2"].shape[0]):
        w1 = torch.cat([params["w1s"][k], params["w1a"][k]], dim=1)  # (hidden, 16)
        y = torch.sigmoid(params["b1"][k] + w1 @ x)
        out.append((params["w2"][k] * y).sum())
    return torch.stack(out)


def grid_inputs(n: int = 7) -> torch.Tensor:
    return torch.tensor([[a, b] for a in np.linspace(-1, 1, n) for b in np.linspace(-1, 1, n)], dtype=torch.float32)


def columns(net: VectorQNet, pairs: list[tuple[torch.Tensor, torch.Tensor]]) -> torch.Tensor:
    """Input columns (seeds=1, 16, k) for (state, action) pairs, padded as the net wants."""
    out = torch.zeros(1, 16, net.columns(len(pairs)))
    for j, (state, action) in enumerate(pairs):
        out[0, :, j] = torch.cat([state, action])
    return out


def test_forward_equals_a_plain_loop():
    net = VectorQNet(3, 50, init_scale=0.5, seeds=(1,))
    state = torch.randn(14, generator=torch.Generator().manual_seed(2))
    grid = grid_inputs()
    _, batched = net.forward(columns(net, [(state, a) for a in grid]))
    brute = torch.stack([reference_q(net.parameters(0), state, a) for a in grid], dim=1)
    torch.testing.assert_close(batched[0, :, : len(grid)], brute, rtol=1e-5, atol=1e-6)
    assert torch.equal(batched[0, :, : len(grid)].argmax(1), brute.argmax(1))


def test_initial_weights_of_a_seed_do_not_depend_on_its_neighbours():
    alone = VectorQNet(3, 50, 0.5, seeds=(7,))
    together = VectorQNet(3, 50, 0.5, seeds=(3, 7))
    for name, value in alone.parameters(0).items():
        assert torch.equal(value, together.parameters(1)[name])


def test_sgd_step_equals_an_autograd_sgd_step():
    net = VectorQNet(3, 50, init_scale=0.5, seeds=(3,))
    state, action = torch.randn(14), torch.tensor([0.3, -0.7])
    mask, target, lr = torch.tensor([1.0, 0.0, 1.0]), torch.tensor([1.0, -1.0, 0.5]), 0.01
    before = net.parameters(0)
    hidden, q = net.forward(columns(net, [(state, action)]))
    net.sgd_step(hidden[..., 0], torch.cat([state, action]).unsqueeze(0), (lr * (target - q[0, :, 0]) * mask).unsqueeze(0))
    params = {k: v.clone().requires_grad_(True) for k, v in before.items()}
    q_ref = reference_q(params, state, action)
    torch.testing.assert_close(q[0, :, 0], q_ref.detach())
    loss = 0.5 * (mask * (target - q_ref) ** 2).sum()
    grads = dict(zip(params, torch.autograd.grad(loss, list(params.values()))))
    for name, value in net.parameters(0).items():
        torch.testing.assert_close(value, before[name] - lr * grads[name], rtol=1e-5, atol=1e-7, msg=name)
        assert torch.equal(value[1], before[name][1]), "a masked component does not move"


def test_sgd_step_moves_every_component_toward_its_own_target():
    net = VectorQNet(3, 50, init_scale=0.3, seeds=(4,))
    state, action = torch.randn(14), torch.tensor([0.5, 0.5])
    hidden, q = net.forward(columns(net, [(state, action)]))
    before = q[0, :, 0].clone()
    target = before + torch.tensor([1.0, -1.0, 0.5])
    net.sgd_step(hidden[..., 0], torch.cat([state, action]).unsqueeze(0), (0.01 * (target - before)).unsqueeze(0))
    after = net.q(state.unsqueeze(0), action.unsqueeze(0))[0]
    assert torch.all((target - after).abs() < (target - before).abs())


def _learner(**kw) -> Learner:
    return Learner(LearnerConfig(**kw), 0.004, np.zeros(14), np.ones(14), 3, seeds=(0,))


def test_action_grid_and_inputs():
    learner = _learner(grid_size=5)
    assert learner.grid.shape == (25, 2)
    assert learner.grid.min() == -0.004 and learner.grid.max() == 0.004
    # inputs 15-16 are (left, right) in the paper's order, normalised to [-1, 1]
    np.testing.assert_allclose(learner.action_inputs(np.array([0.004, -0.002])), [-0.5, 1.0])


def test_exploration_noise_follows_step_8():
    learner = _learner()
    u = np.zeros(2)
    high = np.std([learner.explore(u, -10.0)[0] for _ in range(2000)])
    low = np.std([learner.explore(u, 10.0)[0] for _ in range(2000)])
    assert low < 0.05 * high, "a high reward of the executing behaviour means little noise"
    assert all(abs(learner.explore(u, -50.0)).max() <= 0.004 for _ in range(100)), "clipped to U_q"


def test_seeds_side_by_side_equal_seeds_alone_bit_for_bit():
    """The learner of seeds (0, 1, 2) takes the same steps as three learners of one seed each."""
    seeds = (0, 1, 2)
    cfg = LearnerConfig()
    together = Learner(cfg, 0.004, np.zeros(14), np.ones(14), 3, seeds)
    alone = [Learner(cfg, 0.004, np.zeros(14), np.ones(14), 3, (s,)) for s in seeds]
    rng = np.random.default_rng(0)
    for _ in range(200):
        states, next_states = rng.normal(size=(2, 3, 14)).astype(np.float32)
        u, rewards = rng.uniform(-0.004, 0.004, size=(3, 2)), rng.normal(size=(3, 3)).astype(np.float32)
        terminal, mask = rng.random(3) < 0.1, (rng.random((3, 3)) < 0.7).astype(np.float32)
        q_together = together.step(states, u, rewards, next_states, terminal, mask)
        for i, learner in enumerate(alone):
            q_alone = learner.step(states[i : i + 1], u[i : i + 1], rewards[i : i + 1], next_states[i : i + 1], terminal[i : i + 1], mask[i : i + 1])
            assert np.array_equal(q_together[i], q_alone[0])
    for i, learner in enumerate(alone):
        for name, value in learner.net.parameters(0).items():
            assert torch.equal(value, together.net.parameters(i)[name]), name


def _step_args(seed: int = 0):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(1, 14)).astype(np.float32), np.array([[0.001, 0.002]]), rng.normal(size=(1, 14)).astype(np.float32)


def test_without_cross_criticism_only_the_running_behaviour_learns():
    learner = _learner(cross_criticism=False)
    saved = learner.net.parameters(0)
    states, u, next_states = _step_args()
    learner.step(states, u, np.ones((1, 3)), next_states, np.array([False]), learner.masks[[2]])
    w2 = learner.net.w2[0]
    assert torch.equal(w2[0], saved["w2"][0]) and torch.equal(w2[1], saved["w2"][1]) and not torch.equal(w2[2], saved["w2"][2])


@pytest.mark.parametrize("terminal", [True, False])
def test_targets_bootstrap_with_each_objectives_discount_unless_terminal(terminal):
    cfg = dict(gamma=0.8, gamma_energy=0.95)
    assert LearnerConfig(**cfg).gammas() == (0.95, 0.8, 0.8)
    learner = _learner(**cfg)
    states, u, next_states = _step_args(1)
    reward = np.array([[0.5, -1.0, 2.0]], dtype=np.float32)
    net = VectorQNet(3, 50, LearnerConfig().init_scale, seeds=(0,))
    state, action = torch.from_numpy(states[0]), torch.from_numpy(learner.action_inputs(u)[0].copy())
    grid = torch.from_numpy(learner.action_inputs(learner.grid).copy())
    q_next = torch.stack([reference_q(net.parameters(0), torch.from_numpy(next_states[0]), a) for a in grid], dim=1)
    target = torch.from_numpy(reward[0]) + (0.0 if terminal else 1.0) * torch.tensor([0.95, 0.8, 0.8]) * q_next.max(1).values
    hidden, q = net.forward(columns(net, [(state, action)]))
    net.sgd_step(hidden[..., 0], torch.cat([state, action]).unsqueeze(0), (learner.cfg.lr * (target - q[0, :, 0])).unsqueeze(0))
    learner.step(states, u, reward, next_states, np.array([terminal]), np.ones((1, 3), np.float32))
    for name, value in learner.net.parameters(0).items():
        torch.testing.assert_close(value, net.parameters(0)[name], rtol=0, atol=1e-7)


def test_sgd_batch_equals_an_autograd_sgd_step_on_the_summed_loss():
    """The replay's update: B transitions' gradients summed, at the weights before the step."""
    net = VectorQNet(3, 50, init_scale=0.5, seeds=(4,))
    g = torch.Generator().manual_seed(5)
    pairs = [(torch.randn(14, generator=g), torch.rand(2, generator=g) * 2 - 1) for _ in range(4)]
    targets, lr = torch.randn(4, 3, generator=g), 0.01
    before = net.parameters(0)
    hidden, q = net.forward(columns(net, pairs))
    inputs = torch.stack([torch.cat(p) for p in pairs], dim=1).unsqueeze(0)  # (1, 16, 4)
    step = (lr * (targets.T - q[0, :, :4])).unsqueeze(0)  # (1, 3, 4)
    net.sgd_batch(hidden[..., :4], inputs, step)
    params = {k: v.clone().requires_grad_(True) for k, v in before.items()}
    loss = sum(0.5 * ((targets[b] - reference_q(params, *pairs[b])) ** 2).sum() for b in range(4))
    grads = dict(zip(params, torch.autograd.grad(loss, list(params.values()))))
    for name, value in net.parameters(0).items():
        torch.testing.assert_close(value, before[name] - lr * grads[name], rtol=1e-5, atol=1e-6, msg=name)


@pytest.mark.parametrize("ended_by", ["terminal", "time limit"])
def test_n_step_targets_equal_one_step_updates_of_the_summed_rewards(ended_by):
    """n = 2 over a three-step episode: (s0, a0) moves towards r1 + g r2 + g^2 max Q(s2) at the second
    step; at the episode's end (s1, a1) towards r2 + g r3 and (s2, a2) towards r3, each plus the
    bootstrap from s3 unless it is terminal. A one-step learner given those sums and discounts makes
    the same updates, and what each step returns is the grid at s' before that step's update."""
    cfg = dict(gamma=0.8, gamma_energy=0.95)
    learner, reference = _learner(n_step=2, **cfg), _learner(**cfg)
    rng = np.random.default_rng(3)
    states = rng.normal(size=(4, 1, 14)).astype(np.float32)
    actions = rng.uniform(-0.004, 0.004, size=(3, 1, 2))
    rewards = rng.normal(size=(3, 1, 3))
    mask = np.ones((1, 3), np.float32)
    gammas = np.array(LearnerConfig(**cfg).gammas(), dtype=np.float32)
    terminal = ended_by == "terminal"
    expected_grid = reference.q_grid(states[1])
    assert np.array_equal(learner.step(states[0], actions[0], rewards[0].astype(np.float32), states[1], np.array([False]), mask, np.array([False])), expected_grid)
    assert all(torch.equal(v, reference.net.parameters(0)[k]) for k, v in learner.net.parameters(0).items()), "one pending: no update yet"
    reference._gammas = gammas**2
    reference.step(states[0], actions[0], (rewards[0] + gammas * rewards[1]).astype(np.float32), states[2], np.array([False]), mask)
    reference._gammas = gammas
    learner.step(states[1], actions[1], rewards[1].astype(np.float32), states[2], np.array([False]), mask, np.array([False]))
    reference._gammas = gammas**2
    reference.step(states[1], actions[1], (rewards[1] + gammas * rewards[2]).astype(np.float32), states[3], np.array([terminal]), mask)
    reference._gammas = gammas
    reference.step(states[2], actions[2], rewards[2].astype(np.float32), states[3], np.array([terminal]), mask)
    learner.step(states[2], actions[2], rewards[2].astype(np.float32), states[3], np.array([terminal]), mask, np.array([True]))
    for name, value in learner.net.parameters(0).items():
        torch.testing.assert_close(value, reference.net.parameters(0)[name], rtol=0, atol=1e-6)
    assert learner._pending == [[]], "the episode's end leaves nothing pending (checkpoints fall between trials)"
