"""Multi-dimensional Q-learning with cross-criticism (paper §3.4, Steps 1-8).

At every step every component k of the vector Q-net is moved towards its own target
`r_k(t+1) + gamma * max_a Q_k(s', a)` (no bootstrap from a terminal state): each component is an
off-policy Q-learner of its own objective, whatever behaviour drives the robot. The executing
behaviour p picks the next control as its own argmax over the action grid, plus Gaussian noise of
`sigma = sigma_max / (1 + e^(r_p(t+1)))` (Step 8), clipped to the box. With cross-criticism off,
only component p learns (the ablation).
"""

from __future__ import annotations

import math

import numpy as np
import torch

from pmrobot.learn.backups import SAFE, backup, backup_kinds
from pmrobot.learn.learner_config import LearnerConfig
from pmrobot.learn.qnet import VectorQNet
from pmrobot.physics.torques import torque_grid


class ReplayMemory:
    """The last `capacity` learning transitions of each seed (state and action inputs, rewards, next
    state inputs, terminal, which components learn), as tensors, and a sampling stream per seed."""

    def __init__(self, seeds: tuple[int, ...], capacity: int, state_inputs: int, objectives: int):
        n = len(seeds)
        self.capacity = capacity
        self.states = torch.zeros(n, capacity, state_inputs)
        self.actions = torch.zeros(n, capacity, 2)
        self.rewards = torch.zeros(n, capacity, objectives)
        self.next_states = torch.zeros(n, capacity, state_inputs)
        self.terminal = torch.zeros(n, capacity, dtype=torch.bool)
        self.masks = torch.zeros(n, capacity, objectives)
        self.count = [0] * n
        self.rngs = [np.random.default_rng([seed, 1]) for seed in seeds]

    def push(self, seed: int, state, action, reward, next_state, terminal: bool, mask) -> None:
        i = self.count[seed] % self.capacity
        self.states[seed, i] = torch.from_numpy(state)
        self.actions[seed, i] = torch.from_numpy(action)
        self.rewards[seed, i] = torch.from_numpy(reward)
        self.next_states[seed, i] = torch.from_numpy(next_state)
        self.terminal[seed, i] = bool(terminal)
        self.masks[seed, i] = torch.from_numpy(mask)
        self.count[seed] += 1

    def sample(self, seed: int, size: int) -> torch.Tensor:
        return torch.from_numpy(self.rngs[seed].integers(0, min(self.count[seed], self.capacity), size=size))

    FIELDS = ("states", "actions", "rewards", "next_states", "terminal", "masks")

    def state_dict(self, seed: int) -> dict:
        n = min(self.count[seed], self.capacity)
        tensors = {k: getattr(self, k)[seed, :n].clone() for k in self.FIELDS}
        return {**tensors, "count": self.count[seed], "rng": self.rngs[seed].bit_generator.state}

    def load_state_dict(self, state: dict, seed: int) -> None:
        n = len(state["states"])
        for k in self.FIELDS:
            getattr(self, k)[seed, :n] = state[k]
        self.count[seed] = state["count"]
        self.rngs[seed].bit_generator.state = state["rng"]


class GridActing:
    """What every learner of the vector Q-net shares: one or more seeds (a leading seed axis), each
    with its own random stream, the inputs' normalisation, the action grid, which components learn in
    each behaviour's trials, and the choice rules over the grid. A seed's results do not depend on
    which other seeds share the learner."""

    def __init__(self, cfg: LearnerConfig, bound: float, input_offset: np.ndarray, input_scale: np.ndarray, objectives: int, seeds: tuple[int, ...] = (0,), controllers: tuple | None = None):
        self.cfg = cfg
        self.bound = bound
        self.objectives = objectives
        self.seeds = tuple(seeds)
        self.rngs = [np.random.default_rng(seed) for seed in self.seeds]
        self._offset = np.asarray(input_offset, dtype=np.float32)
        self._scale = np.asarray(input_scale, dtype=np.float32)
        self.grid = torque_grid(bound, cfg.grid_size)  # (candidates, 2) as [u_qr, u_ql]
        # Which components learn in behaviour p's trials: all of them, or only p (the ablation); and of
        # those only the ones whose behaviour drives on p's controller (`controllers[k]`, one per
        # behaviour; None: one controller for all): a torque u_q means the same only on the same u_c.
        self.masks = np.ones((objectives, objectives), np.float32) if cfg.cross_criticism else np.eye(objectives, dtype=np.float32)
        if controllers is not None:
            self.masks *= np.array([[a == b for b in controllers] for a in controllers], dtype=np.float32)
        self.track_td = False
        """report TD errors (`take_td_error`; live logs), so that a plain run does not pay for them"""

    @property
    def input_offset(self) -> np.ndarray:
        """Subtracted from an observation before the net sees it (see `state_inputs`)."""
        return self._offset

    @property
    def input_scale(self) -> np.ndarray:
        """An observation's divisor after the offset (see `state_inputs`)."""
        return self._scale

    def state_inputs(self, observations: np.ndarray) -> np.ndarray:
        """Q-net inputs 1-14 per seed: the observations (seeds, 14) normalised to O(1), float32."""
        return (np.asarray(observations, dtype=np.float32) - self._offset) / self._scale

    def action_inputs(self, u_q: np.ndarray) -> np.ndarray:
        """Q-net inputs 15-16 in the paper's order (left, right), over the bound: [-1, 1], float32."""
        u_q = np.asarray(u_q, dtype=np.float32)
        return u_q[..., ::-1] / self.bound

    def greedy(self, q_grid: np.ndarray, behaviour: int) -> np.ndarray:
        """Behaviour's argmax torque pair on the grid (first of ties), from one seed's (objectives, candidates)."""
        return self.grid[int(np.argmax(q_grid[behaviour]))]

    def act(self, q_grid: np.ndarray, behaviour: int, reward: float, seed: int = 0, learning: bool = False) -> np.ndarray:
        """Behaviour's torque pair from one seed's grid (objectives, candidates): the greedy one, explored
        on (`explore`) in a learning trial; `reward`: the behaviour's last reward (Step 8's noise)."""
        u_opt = self.greedy(q_grid, behaviour)
        return self.explore(u_opt, reward, seed) if learning else u_opt

    def random_action(self, seed: int = 0) -> np.ndarray:
        """A random-behaviour trial's torque: uniform over the box."""
        return self.rngs[seed].uniform(-self.bound, self.bound, size=2)

    hold = 1
    """control steps a chosen torque pair is kept (the paper's learner chooses every step)"""

    def holding(self, seed: int) -> bool:
        """Seed `seed` keeps last step's torque pair this step (the paper's learner chooses every step)."""
        return False

    def load_net(self, params: dict, seed: int = 0) -> None:
        """Seed `seed`'s Q-net weights, as saved in a model.pt (`self.net.parameters`)."""
        self.net.load_parameters(params, seed)


class Learner(GridActing):
    """The paper's online learner: the vector Q-nets of one or more seeds, and the update and
    exploration rules of Steps 6-8."""

    def __init__(self, cfg: LearnerConfig, bound: float, input_offset: np.ndarray, input_scale: np.ndarray, objectives: int, seeds: tuple[int, ...] = (0,), controllers: tuple | None = None):
        super().__init__(cfg, bound, input_offset, input_scale, objectives, seeds, controllers)
        self.net = VectorQNet(objectives, cfg.hidden, cfg.init_scale, self.seeds, state_inputs=len(input_offset))
        self.target = self.net.copy() if cfg.target_tau > 0 else None
        self.replay = ReplayMemory(self.seeds, cfg.replay_capacity, self.net.state_inputs, objectives) if cfg.replay else None
        # Input columns of the batched forward pass: 0 is a transition's (s, a); 1..C are s' with each
        # candidate of the grid (rows 14-15 hold the grid for good); the rest pad (see VectorQNet.columns).
        candidates = len(self.grid)
        self._states = self.net.state_inputs
        self._inputs = np.zeros((len(self.seeds), self.net.inputs, self.net.columns(1 + candidates)), dtype=np.float32)
        self._inputs[:, self._states :, 1 : 1 + candidates] = self.action_inputs(self.grid).T
        self._candidates = slice(1, 1 + candidates)
        self.sigma_max = cfg.sigma_max_factor * bound
        self._lr = np.full((len(self.seeds), 1), cfg.lr, dtype=np.float32)
        self._gammas = np.array(cfg.gammas()[:objectives], dtype=np.float32)
        self._kinds = backup_kinds(cfg.safe_backup, objectives)
        self._maximin = "maximin" in self._kinds
        self._pending: list[list] | None = [[] for _ in self.seeds] if cfg.n_step > 1 else None  # n-step: (s, a), r, mask
        # Sum of |TD error| and count of updates per seed and component, since `take_td_error`.
        self._td_sum = np.zeros((len(self.seeds), objectives))
        self._td_count = np.zeros((len(self.seeds), objectives))

    def _forward(self, states: np.ndarray) -> tuple[torch.Tensor, np.ndarray]:
        """The forward pass over the input columns, with `states` (seeds, 14) beside every grid torque."""
        self._inputs[:, : self._states, self._candidates] = states[:, :, None]
        hidden, q = self.net.forward(torch.from_numpy(self._inputs))
        return hidden, q.numpy()

    def q_grid(self, states: np.ndarray) -> np.ndarray:
        """(seeds, objectives, candidates) Q values over the action grid at states (seeds, 14)."""
        return self._forward(states)[1][:, :, self._candidates]

    def set_schedule(self, trial: int, trials: int, seed: int = 0) -> None:
        """Seed `seed`'s step size for its 0-based `trial` of `trials` (see `lr_final_factor`)."""
        cfg = self.cfg
        self._lr[seed] = cfg.lr if cfg.lr_final_factor == 1.0 else cfg.lr * (1.0 - (1.0 - cfg.lr_final_factor) * trial / max(trials - 1, 1))

    def explore(self, u_opt: np.ndarray, reward: float, seed: int = 0) -> np.ndarray:
        """Step 8: u_opt + N(0, sigma_max / (1 + e^r)), clipped to the box (`seed`: index into the seeds)."""
        sigma = self.sigma_max / (1.0 + math.exp(min(reward, 50.0)))
        return np.clip(u_opt + self.rngs[seed].normal(0.0, sigma, size=2), -self.bound, self.bound)

    def step(self, states: np.ndarray, u_q: np.ndarray, rewards: np.ndarray, next_states: np.ndarray, terminal: np.ndarray, mask: np.ndarray, ended: np.ndarray | None = None) -> np.ndarray:
        """Steps 6-7 for every seed's last transition (s, u_q, r, s') and every component where `mask`
        (seeds, objectives) is 1; the target bootstraps from max_a Q_k(s', a) unless `terminal`.
        `ended` (seeds,): the episode ended at s' (terminal, or cut off by the time limit; default:
        `terminal`), which n-step returns need to know.

        One forward pass gives Q(s, u_q) and the grid at s'; returns the grid Q at s' (seeds,
        objectives, candidates), as it was before the update.
        """
        transition = np.concatenate([states, self.action_inputs(u_q)], axis=1)  # (seeds, 16)
        if self._pending is not None:
            return self._n_step(transition, states, u_q, rewards, next_states, terminal, mask, terminal if ended is None else ended)
        self._inputs[:, :, 0] = transition
        hidden, q = self._forward(next_states)
        q_next = q[:, :, self._candidates]
        if mask.any():
            self._td_step(hidden, q, transition, rewards, self._gammas, terminal, mask, ended)
            if self.replay is not None:
                self._replayed(states, u_q, rewards, next_states, terminal, mask)
            if self.target is not None:
                self.target.follow(self.net, self.cfg.target_tau)
        return q_next

    def _td_step(self, hidden, q, transition, returns, reach, terminal, mask, ended=None) -> None:
        """One SGD step of every seed's column-0 transition `(s, a)` (its inputs `transition`) towards
        `returns + reach * max_a Q(s', a)`, or `returns` alone where `terminal`: the max over the grid
        at s' from the forward pass (`q`), or from the target network if there is one."""
        ahead = q[:, :, self._candidates] if self.target is None else self.target.forward(torch.from_numpy(self._inputs))[1].numpy()[:, :, self._candidates]
        reach = np.where(np.asarray(terminal, dtype=bool)[:, None], 0.0, np.broadcast_to(reach, returns.shape))
        if self._maximin and ended is not None:
            reach[np.asarray(ended, dtype=bool), SAFE] = 0.0  # a run cut off by the time limit ends there for the safe margin
        targets = backup(returns, reach, ahead.max(axis=2), self._kinds).astype(np.float32)
        td = targets - q[:, :, 0]
        if self.track_td:
            self._td_sum += np.abs(td) * mask
            self._td_count += mask
        self.net.sgd_step(hidden[..., 0], torch.from_numpy(transition), torch.from_numpy((self._lr * td * mask).astype(np.float32)))

    def _n_step(self, transition, states, u_q, rewards, next_states, terminal, mask, ended) -> np.ndarray:
        """`step` with n-step returns: this step's transition joins each seed's pending ones; a seed
        with n pending moves its oldest towards sum_i gamma^i r_i + gamma^n max_a Q(s', a); a seed
        whose episode ended moves them all, oldest first (no bootstrap if `terminal`), and starts afresh."""
        n, terminal = self.cfg.n_step, np.asarray(terminal, dtype=bool)
        ended = np.asarray(ended, dtype=bool) | terminal
        for s, pending in enumerate(self._pending):
            if mask[s].any():
                pending.append((transition[s].copy(), np.asarray(rewards[s], dtype=np.float64), mask[s].copy()))
        q_next = None
        while True:
            due = [s for s, p in enumerate(self._pending) if p and (ended[s] or len(p) >= n)]
            if q_next is not None and not due:
                break
            step_mask = np.zeros((len(self.seeds), self.objectives), dtype=np.float32)
            returns = np.zeros((len(self.seeds), self.objectives))
            reach = np.ones((len(self.seeds), self.objectives))
            for s in due:
                pending = self._pending[s]
                self._inputs[s, :, 0] = pending[0][0]
                step_mask[s] = pending[0][2]
                powers = self._gammas[None, :].astype(np.float64) ** np.arange(len(pending))[:, None]
                returns[s] = (powers * np.stack([r for _, r, _ in pending])).sum(axis=0)
                reach[s] = self._gammas.astype(np.float64) ** len(pending)
            hidden, q = self._forward(next_states)
            if q_next is None:
                q_next = q[:, :, self._candidates].copy()  # before any update: what the next action sees
            if not due:
                break
            self._td_step(hidden, q, self._inputs[:, :, 0].copy(), returns, reach, terminal, step_mask)
            if self.target is not None:
                self.target.follow(self.net, self.cfg.target_tau)
            for s in due:
                self._pending[s].pop(0)
        for s in np.flatnonzero(ended):
            self._pending[s].clear()
        if self.replay is not None and mask.any():
            self._replayed(states, u_q, rewards, next_states, terminal, mask)
        return q_next

    def _replayed(self, states, u_q, rewards, next_states, terminal, mask) -> None:
        """Remember this step's learning transitions, then one SGD step per seed on the mean TD error of
        `replay` transitions drawn from its memory (seeds with fewer remembered sit this one out)."""
        memory, size = self.replay, self.cfg.replay
        actions = self.action_inputs(u_q)
        for s in range(len(self.seeds)):
            if mask[s].any():
                memory.push(s, states[s], actions[s], rewards[s].astype(np.float32), next_states[s], terminal[s], mask[s])
        ready = [s for s in range(len(self.seeds)) if memory.count[s] >= size]
        if not ready:
            return
        seeds, candidates, n_in = len(self.seeds), len(self.grid), self.net.inputs
        inputs = torch.zeros(seeds, n_in, self.net.columns(size * (1 + candidates)))
        picks = {s: memory.sample(s, size) for s in ready}
        grid = torch.from_numpy(self.action_inputs(self.grid))  # (candidates, 2)
        for s, idx in picks.items():
            inputs[s, : self._states, :size] = memory.states[s, idx].T
            inputs[s, self._states :, :size] = memory.actions[s, idx].T
            ahead = inputs[s, :, size : size * (1 + candidates)].view(n_in, size, candidates)
            ahead[: self._states] = memory.next_states[s, idx].T.unsqueeze(-1)
            ahead[self._states :] = grid.T.unsqueeze(1)
        hidden, q = self.net.forward(inputs)
        net_ahead = self.target if self.target is not None else self.net
        q_ahead = (q if net_ahead is self.net else net_ahead.forward(inputs)[1])[:, :, size : size * (1 + candidates)]
        best = q_ahead.reshape(seeds, self.objectives, size, candidates).amax(-1)  # (seeds, objectives, size)
        step = torch.zeros(seeds, self.objectives, size)
        gammas = torch.from_numpy(self._gammas).view(1, -1, 1)
        for s, idx in picks.items():
            rewards_b = memory.rewards[s, idx].T  # (objectives, size)
            target = torch.where(memory.terminal[s, idx].unsqueeze(0), rewards_b, rewards_b + gammas[0] * best[s])
            step[s] = float(self._lr[s, 0]) / size * (target - q[s, :, :size]) * memory.masks[s, idx].T
        self.net.sgd_batch(hidden[..., :size], inputs[:, :, :size], step)

    def take_td_error(self, seed: int = 0) -> np.ndarray:
        """Seed `seed`'s mean |TD error| per component over the updates since the last call (NaN where
        none), and start counting again."""
        count = self._td_count[seed]
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = np.where(count > 0, self._td_sum[seed] / count, np.nan)
        self._td_sum[seed] = 0.0
        self._td_count[seed] = 0.0
        return mean

    # -- checkpoints ------------------------------------------------------------------------

    def state_dict(self, seed: int = 0) -> dict:
        """One seed's weights and random stream (`seed`: index into the seeds)."""
        state = {"net": self.net.parameters(seed), "rng": self.rngs[seed].bit_generator.state}
        if self.target is not None:
            state["target"] = self.target.parameters(seed)
        if self.replay is not None:
            state["replay"] = self.replay.state_dict(seed)
        return state

    def load_state_dict(self, state: dict, seed: int = 0) -> None:
        self.net.load_parameters(state["net"], seed)
        self.rngs[seed].bit_generator.state = state["rng"]
        if self.target is not None:  # a final model has no target: it starts from the nets
            self.target.load_parameters(state.get("target", state["net"]), seed)
        if self.replay is not None and "replay" in state:
            self.replay.load_state_dict(state["replay"], seed)
