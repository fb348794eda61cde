"""The vector Q-net: batched grid max equals brute force, hand gradients equal autograd, TD moves each component."""

import numpy as np
import torch

from pmrobot.learner import Learner, LearnerConfig
from pmrobot.qnet import VectorQNet


def reference_q(net: VectorQNet, state: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
    """The paper's eqs. 2-4 written plainly: 16 inputs, one network per objective."""
    x = torch.cat([state, action])
    out = []
    for k in range(net.objectives):
        w1 = torch.cat([net.w1s[k], net.w1a[k]], dim=1)  # (hidden, 16)
        y = torch.sigmoid(net.b1[k] + w1 @ x)
        out.append((net.w2[k] * y).sum())
    return torch.stack(out)


def test_grid_max_equals_brute_force_loop():
    net = VectorQNet(3, 50, init_scale=0.5, seed=1)
    state = torch.randn(14, generator=torch.Generator().manual_seed(2))
    grid = torch.tensor([[a, b] for a in np.linspace(-1, 1, 7) for b in np.linspace(-1, 1, 7)], dtype=torch.float32)
    batched = net.q_grid(net.state_part(state), grid)  # (3, 49)
    brute = torch.stack([reference_q(net, state, a) for a in grid], dim=1)
    torch.testing.assert_close(batched, brute, rtol=1e-5, atol=1e-6)
    assert torch.equal(batched.argmax(1), brute.argmax(1))
    torch.testing.assert_close(batched.max(1).values, brute.max(1).values)


def test_hand_gradients_equal_autograd():
    net = VectorQNet(3, 50, init_scale=0.5, seed=3)
    state, action = torch.randn(14), torch.tensor([0.3, -0.7])
    q, grads = net.gradients(state, action)
    params = {k: v.clone().requires_grad_(True) for k, v in net.parameters().items()}
    probe = VectorQNet(3, 50, seed=0)
    probe.load_parameters(params)
    for name, value in params.items():
        setattr(probe, name, value)
    q_auto = reference_q(probe, state, action)
    torch.testing.assert_close(q, q_auto.detach())
    for k in range(3):
        auto = torch.autograd.grad(q_auto[k], list(params.values()), retain_graph=True)
        for (name, _), g in zip(params.items(), auto):
            torch.testing.assert_close(grads[name][k], g[k], msg=f"d Q_{k} / d {name}")
            others = [j for j in range(3) if j != k]
            assert torch.all(g[others] == 0), "components share no weights"


def test_td_update_moves_every_component_toward_its_own_target():
    net = VectorQNet(3, 50, init_scale=0.3, seed=4)
    state, action = torch.randn(14), torch.tensor([0.5, 0.5])
    before = net.q(state, action)
    target = before + torch.tensor([1.0, -1.0, 0.5])
    delta = net.td_update(state, action, target, lr=0.01, mask=torch.ones(3))
    after = net.q(state, action)
    torch.testing.assert_close(delta, target - before)
    assert torch.all((target - after).abs() < (target - before).abs())
    assert after[0] > before[0] and after[1] < before[1] and after[2] > before[2]


def test_masked_components_do_not_learn():
    net = VectorQNet(3, 50, init_scale=0.3, seed=5)
    saved = {k: v.clone() for k, v in net.parameters().items()}
    net.td_update(torch.randn(14), torch.tensor([0.1, 0.2]), torch.tensor([5.0, 5.0, 5.0]), lr=0.01, mask=torch.tensor([0.0, 1.0, 0.0]))
    for name, value in net.parameters().items():
        assert torch.equal(value[0], saved[name][0]) and torch.equal(value[2], saved[name][2])
        assert not torch.equal(value[1], saved[name][1])


def _learner(**kw) -> Learner:
    return Learner(LearnerConfig(**kw), 0.004, np.zeros(14), np.ones(14), 3, seed=0)


def test_action_grid_and_inputs():
    learner = _learner(grid_size=5)
    assert learner.grid.shape == (25, 2)
    assert learner.grid.min() == -0.004 and learner.grid.max() == 0.004
    # inputs 15-16 are (left, right) in the paper's order, normalised to [-1, 1]
    np.testing.assert_allclose(learner.action_inputs(np.array([0.004, -0.002])).numpy(), [-0.5, 1.0])


def test_exploration_noise_follows_step_8():
    learner = _learner()
    u = np.zeros(2)
    high = np.std([learner.explore(u, -10.0)[0] for _ in range(2000)])
    low = np.std([learner.explore(u, 10.0)[0] for _ in range(2000)])
    assert low < 0.05 * high, "a high reward of the executing behaviour means little noise"
    assert all(abs(learner.explore(u, -50.0)).max() <= 0.004 for _ in range(100)), "clipped to U_q"


def test_without_cross_criticism_only_the_running_behaviour_learns():
    learner = _learner(cross_criticism=False)
    saved = {k: v.clone() for k, v in learner.net.parameters().items()}
    learner.update(torch.randn(14), np.array([0.001, 0.0]), np.array([1.0, 1.0, 1.0]), torch.zeros(3), False, behaviour=2)
    w2 = learner.net.w2
    assert torch.equal(w2[0], saved["w2"][0]) and torch.equal(w2[1], saved["w2"][1]) and not torch.equal(w2[2], saved["w2"][2])


def test_terminal_steps_do_not_bootstrap():
    a, b = _learner(), _learner()
    state, u = torch.randn(14), np.array([0.001, 0.002])
    big = torch.full((3,), 100.0)
    da = a.update(state, u, np.zeros(3), big, True, 0)
    db = b.update(state, u, np.zeros(3), torch.zeros(3), False, 0)
    torch.testing.assert_close(da, db)


def test_each_objective_bootstraps_with_its_own_discount():
    a = _learner(gamma=0.8, gamma_energy=0.95)
    assert LearnerConfig(gamma=0.8, gamma_energy=0.95).gammas() == (0.95, 0.8, 0.8)
    state, u = torch.randn(14), np.array([0.0, 0.0])
    q = a.net.q(state, a.action_inputs(u))
    delta = a.update(state, u, np.zeros(3), torch.ones(3), False, 0)
    torch.testing.assert_close(delta, torch.tensor([0.95, 0.8, 0.8]) - q)
