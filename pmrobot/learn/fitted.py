"""Fitted vector Q-iteration: the batch learner made for a (state, action)-input Q-net.

Neural fitted Q-iteration (Riedmiller, ECML 2005) keeps every transition and, every so often, refits
the net on the whole store towards targets computed from a frozen copy of itself; multi-objective
fitted Q-iteration (Castelletti, Pianosi & Restelli) does the same with one target per objective.
With a vector Q-net this is cross-criticism: every component is fitted to its own target
`R_k + gamma_k^n max_a Q_k(s', a)` on every stored transition, whichever behaviour drove it (with
cross-criticism off, a component is fitted only on its own behaviour's transitions).

The net is one tanh network over [state, action] with one output per objective (`FittedQNet`), or
(`fit_net: heads`, DQN's form) over the state alone with one output per objective and grid pair.
Between refits its weights do not change, so acting runs on numpy copies of them: one small matrix
product per choice. A refit is `fit_iterations` rounds of: the targets from the net as it is (one
batched product over the grid) of the whole store, or (`fit_targets: drawn`) of the transitions the
round's minibatches draw, or (`pool`) of a pool of `fit_target_pool` transitions drawn from the
store that the round's minibatches draw from, then `fit_batches` Adam minibatches on them.

The chosen torque pair is held for `action_hold` control steps; a stored transition spans the hold,
its rewards summed with their discounts (a semi-Markov step), so that the bootstrap reaches further.
"""

from __future__ import annotations

import collections
import math
import time

import numpy as np
import torch

from pmrobot.learn.backups import SAFE, backup, backup_kinds
from pmrobot.learn.learner import GridActing
from pmrobot.learn.learner_config import LearnerConfig

STORE_FIELDS = ("states", "actions", "returns", "next_states", "reach", "masks")
"""a stored transition: the state and action inputs at the hold's start, the discounted sum of its
rewards per objective, the state inputs at its end, gamma^steps per objective (0: terminal), and
which components learn from it"""

TRIAL_STREAM = 7_002
"""learner.trial_streams: trial t of seed s explores with generator (s, TRIAL_STREAM, t)"""

TARGET_CHUNK = 4096
"""transitions whose grid targets are computed in one product (4096 x 25 candidates x 64 units: 26 MB)"""


def store_widths(state_inputs: int, objectives: int) -> dict[str, int]:
    """The float32 columns of each STORE_FIELDS entry of a transition."""
    return {"states": state_inputs, "actions": 2, "returns": objectives, "next_states": state_inputs, "reach": objectives, "masks": objectives}


def store_bytes(cfg: LearnerConfig, state_inputs: int, objectives: int) -> int:
    """The most memory one seed's store can take [bytes], float32 throughout."""
    return cfg.store_capacity * 4 * sum(store_widths(state_inputs, objectives).values())


class TransitionStore:
    """One seed's transitions in numpy arrays that grow (doubling) up to `capacity`, after which the
    oldest are overwritten."""

    def __init__(self, capacity: int, state_inputs: int, objectives: int):
        self.capacity = capacity
        self.widths = store_widths(state_inputs, objectives)
        self.arrays = {k: np.zeros((0, w), dtype=np.float32) for k, w in self.widths.items()}
        self.count = 0
        """transitions pushed in all (the store holds the last min(count, capacity))"""

    def __len__(self) -> int:
        return min(self.count, self.capacity)

    def push(self, **row) -> None:
        i = self.count % self.capacity
        if i >= len(self.arrays["states"]):
            size = min(self.capacity, max(1024, 2 * len(self.arrays["states"])))
            for k, a in self.arrays.items():
                grown = np.zeros((size, self.widths[k]), dtype=np.float32)
                grown[: len(a)] = a
                self.arrays[k] = grown
        for k in STORE_FIELDS:
            self.arrays[k][i] = row[k]
        self.count += 1

    def extend(self, rows: dict[str, np.ndarray]) -> None:
        """Push every row of `rows` (STORE_FIELDS -> (n, width) arrays), in order, as `push` would."""
        for i in range(len(rows["states"])):
            self.push(**{k: rows[k][i] for k in STORE_FIELDS})

    def take(self) -> dict[str, np.ndarray]:
        """The transitions held (copies), in push order while under capacity, and the store emptied."""
        rows = {k: self.filled(k).copy() for k in STORE_FIELDS}
        self.count = 0
        return rows

    def filled(self, name: str) -> np.ndarray:
        return self.arrays[name][: len(self)]

    def state_dict(self) -> dict:
        return {**{k: torch.from_numpy(self.filled(k).copy()) for k in STORE_FIELDS}, "count": self.count}

    def load_state_dict(self, state: dict) -> None:
        n = len(state["states"])
        self.arrays = {k: np.zeros((max(n, 1024) if n < self.capacity else n, self.widths[k]), dtype=np.float32) for k in STORE_FIELDS}
        for k in STORE_FIELDS:
            self.arrays[k][:n] = state[k].numpy()
        self.count = int(state["count"])


class GroupedMLP(torch.nn.Module):
    """`groups` tanh networks of the same widths over the same inputs, evaluated together, each with a
    linear output layer: one group of every objective's output (a shared trunk), or one group per
    objective (the paper's one network per objective)."""

    def __init__(self, widths: list[int], groups: int, generator: torch.Generator):
        super().__init__()
        self.weights, self.biases = torch.nn.ParameterList(), torch.nn.ParameterList()
        last = len(widths) - 2
        for i, (n_in, n_out) in enumerate(zip(widths[:-1], widths[1:])):
            bound = 0.0 if i == last else 1.0 / math.sqrt(n_in)  # torch's default, but for a last layer of zeros
            self.weights.append(torch.nn.Parameter((torch.rand(groups, n_out, n_in, generator=generator) * 2 - 1) * bound))
            self.biases.append(torch.nn.Parameter((torch.rand(groups, n_out, generator=generator) * 2 - 1) * bound))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """(rows, outputs of every group) for input rows (rows, inputs)."""
        h = x.unsqueeze(0)
        for i, (w, b) in enumerate(zip(self.weights, self.biases)):
            h = torch.matmul(h, w.transpose(1, 2)) + b.unsqueeze(1)  # (groups, rows, width)
            if i < len(self.weights) - 1:
                h = torch.tanh(h)
        return h.permute(1, 0, 2).reshape(x.shape[0], -1)


class FittedQNet:
    """Each seed's network: `fit_layers` tanh layers of `fit_hidden` units over the state and action
    inputs and a linear output per objective (`fit_net: pair_input`), or over the state alone and a
    linear output per objective and grid pair (`heads`, `candidates` of them), shared by the
    objectives or one network each (`fit_shared`), and per objective the mean and spread that the
    outputs are in units of (Q = output x spread + mean)."""

    def __init__(self, cfg: LearnerConfig, state_inputs: int, objectives: int, seeds: tuple[int, ...], candidates: int = 1):
        self.state_inputs, self.objectives = state_inputs, objectives
        self.groups = 1 if cfg.fit_shared else objectives
        self.heads = candidates if cfg.fit_net == "heads" else 0
        """grid pairs scored per objective in one row (0: the pair is an input)"""
        per_group = objectives // self.groups
        widths = [state_inputs + (0 if self.heads else 2)] + [cfg.fit_hidden] * cfg.fit_layers + [per_group * max(self.heads, 1)]
        # the objective of each output unit of each group (heads: objective-major over the grid)
        self._unit = torch.arange(objectives).view(self.groups, per_group).repeat_interleave(max(self.heads, 1), dim=1)
        # The last layer starts at zeros: every Q is 0 until the first refit, so that the first
        # targets' units (`restandardise`) do not magnify a random output.
        self.nets = [GroupedMLP(widths, self.groups, torch.Generator().manual_seed(seed)) for seed in seeds]
        self.out_mean = [torch.zeros(objectives) for _ in seeds]
        self.out_std = [torch.ones(objectives) for _ in seeds]

    def layers(self, seed: int) -> list[tuple[torch.Tensor, torch.Tensor]]:
        """Seed `seed`'s (weight (groups, out, in), bias (groups, out)) per layer."""
        net = self.nets[seed]
        return list(zip(net.weights, net.biases))

    def parameters(self, seed: int = 0) -> dict[str, torch.Tensor]:
        """Seed `seed`'s tensors in the saved format: fit.layerI.weight / .bias, fit.out_mean, fit.out_std."""
        out = {}
        for i, (w, b) in enumerate(self.layers(seed)):
            out[f"fit.layer{i}.weight"] = w.detach().clone()
            out[f"fit.layer{i}.bias"] = b.detach().clone()
        out["fit.out_mean"], out["fit.out_std"] = self.out_mean[seed].clone(), self.out_std[seed].clone()
        return out

    def load_parameters(self, params: dict[str, torch.Tensor], seed: int = 0) -> None:
        if set(params) != set(self.parameters(seed)):
            raise KeyError(f"fitted net tensors {sorted(params)} are not those of this config's net")
        with torch.no_grad():
            for i, (w, b) in enumerate(self.layers(seed)):
                w.copy_(params[f"fit.layer{i}.weight"])
                b.copy_(params[f"fit.layer{i}.bias"])
        self.out_mean[seed] = params["fit.out_mean"].clone().float()
        self.out_std[seed] = params["fit.out_std"].clone().float()

    def values(self, seed: int, inputs: torch.Tensor) -> torch.Tensor:
        """Q in reward units: (rows, objectives) for input rows (rows, state + 2); with heads
        (rows, objectives, candidates) for state rows (rows, state)."""
        if self.heads:
            return self.nets[seed](inputs).view(len(inputs), self.objectives, self.heads) * self.out_std[seed][:, None] + self.out_mean[seed][:, None]
        return self.nets[seed](inputs) * self.out_std[seed] + self.out_mean[seed]

    def fit_outputs(self, seed: int, inputs: torch.Tensor, pairs: torch.Tensor | None) -> torch.Tensor:
        """The outputs (rows, objectives), in their standardised units, that a refit moves: of each
        row's (state, pair) input; with heads, of each state row's head of grid pair `pairs` (rows,)."""
        out = self.nets[seed](inputs)
        if not self.heads:
            return out
        out = out.view(len(inputs), self.objectives, self.heads)
        return out.gather(2, pairs.view(-1, 1, 1).expand(-1, self.objectives, 1)).squeeze(2)

    def restandardise(self, seed: int, mean: torch.Tensor, std: torch.Tensor) -> None:
        """Change the output units to (mean, std) and rescale the last layer so that Q does not change."""
        w, b = self.layers(seed)[-1]
        old_mean, old_std = self.out_mean[seed], self.out_std[seed]
        with torch.no_grad():
            if self.heads:  # every output unit in its objective's units
                unit = self._unit
                w.mul_((old_std / std)[unit].unsqueeze(2))
                b.copy_((b * old_std[unit] + old_mean[unit] - mean[unit]) / std[unit])
            else:
                shape = (self.groups, -1)
                w.mul_((old_std / std).view(*shape, 1))
                b.copy_((b * old_std.view(shape) + old_mean.view(shape) - mean.view(shape)) / std.view(shape))
        self.out_mean[seed], self.out_std[seed] = mean.clone(), std.clone()


class FittedLearner(GridActing):
    """The fitted learner of one or more seeds, with the online `Learner`'s interface to the rollouts:
    `q_grid`, `greedy`, `explore`, `random_action`, `holding`, `step`, `set_schedule`, checkpoints."""

    def __init__(self, cfg: LearnerConfig, bound: float, input_offset: np.ndarray, input_scale: np.ndarray, objectives: int, seeds: tuple[int, ...] = (0,), controllers: tuple | None = None):
        super().__init__(cfg, bound, input_offset, input_scale, objectives, seeds, controllers)
        self.hold = cfg.action_hold
        states = len(self._offset)
        self.net = FittedQNet(cfg, states, objectives, self.seeds, candidates=len(self.grid))
        self.stores = [TransitionStore(cfg.store_capacity, states, objectives) for _ in self.seeds]
        self.fit_rngs = [np.random.default_rng([seed, 2]) for seed in self.seeds]
        self._gammas = np.array(cfg.gammas()[:objectives], dtype=np.float64)
        self._powers = self._gammas[None, :] ** np.arange(cfg.action_hold + 1)[:, None]  # gamma^k per step of a hold
        self._kinds = backup_kinds(cfg.safe_backup, objectives)
        self._maximin = "maximin" in self._kinds  # the safe column of a hold's returns is its least margin
        self._epsilon = np.full(len(self.seeds), cfg.epsilon_start)
        self._segment_left = np.zeros(len(self.seeds), dtype=int)  # random_segment: choices left of the running pair
        self._segment_pair = np.zeros((len(self.seeds), 2))
        self._grid_actions = self.action_inputs(self.grid)  # (candidates, 2)
        n = len(self.seeds)
        # The running hold of each seed: steps so far, its start's inputs and action, its discounted rewards.
        self._held = np.zeros(n, dtype=int)
        self._start = np.zeros((n, states), dtype=np.float32)
        self._action = np.zeros((n, 2), dtype=np.float32)
        self._returns = np.zeros((n, objectives))
        self._fit_td = [np.full(objectives, np.nan) for _ in self.seeds]
        # n_step > 1: each seed's holds of the running episode not yet stored, oldest first, each
        # [start, action, returns, reach, next state, mask] with the later holds' rewards folded in
        self._pending: list[collections.deque] = [collections.deque() for _ in self.seeds]
        self.fit_seconds = 0.0
        """wall time spent in refits (for `pmrobot bench`)"""
        self._acting = [self._numpy_weights(s) for s in range(n)]

    # -- acting ---------------------------------------------------------------------------------

    def _numpy_weights(self, seed: int) -> tuple:
        """The frozen net of `seed` for acting: the grid's share of the first layer computed once."""
        layers = [(w.detach().numpy().astype(np.float32), b.detach().numpy().astype(np.float32)) for w, b in self.net.layers(seed)]
        if self.net.heads:
            return layers, None, None, self.net.out_mean[seed].numpy(), self.net.out_std[seed].numpy()
        (w0, b0), states = layers[0], self.net.state_inputs
        first_grid = self._grid_actions @ w0[:, :, states:].transpose(0, 2, 1) + b0[:, None, :]  # (groups, candidates, hidden)
        return layers, first_grid, w0[:, :, :states], self.net.out_mean[seed].numpy(), self.net.out_std[seed].numpy()

    def _grid_values(self, seed: int, state: np.ndarray) -> np.ndarray:
        layers, first_grid, w0s, mean, std = self._acting[seed]
        if first_grid is None:  # heads: one row, the state, through every group
            h = np.asarray(state, dtype=np.float32)[None, :]
            for i, (w, b) in enumerate(layers):
                h = np.einsum("goi,gi->go", w, np.broadcast_to(h, (len(w), h.shape[1]))) + b
                if i < len(layers) - 1:
                    h = np.tanh(h)
            return h.reshape(self.objectives, -1) * std[:, None] + mean[:, None]  # (objectives, candidates)
        h = np.tanh(first_grid + (w0s @ state)[:, None, :])
        for w, b in layers[1:-1]:
            h = np.tanh(h @ w.transpose(0, 2, 1) + b[:, None, :])
        w, b = layers[-1]
        out = h @ w.transpose(0, 2, 1) + b[:, None, :]  # (groups, candidates, outputs)
        return (out.transpose(1, 0, 2).reshape(len(first_grid[0]), -1) * std + mean).T  # (objectives, candidates)

    def q_grid(self, states: np.ndarray) -> np.ndarray:
        """(seeds, objectives, candidates) Q values over the action grid at states (seeds, inputs)."""
        return np.stack([self._grid_values(s, states[s]) for s in range(len(self.seeds))])

    def explore(self, u_opt: np.ndarray, reward: float, seed: int = 0) -> np.ndarray:
        """epsilon-greedy: a uniformly random grid torque pair with the trial's epsilon, else u_opt."""
        rng = self.rngs[seed]
        if rng.random() < self._epsilon[seed]:
            return self.grid[int(rng.integers(len(self.grid)))]
        return u_opt

    def random_action(self, seed: int = 0) -> np.ndarray:
        """A random trial's torque pair: uniform over the box at every choice, or (`random_segment` N)
        a uniform grid pair kept for a geometric number of choices of mean N."""
        if not self.cfg.random_segment and not self.net.heads:
            return super().random_action(seed)
        rng = self.rngs[seed]
        if not self.cfg.random_segment:  # heads: a head scores only grid pairs
            return self.grid[int(rng.integers(len(self.grid)))]
        if self._segment_left[seed] <= 0:
            self._segment_pair[seed] = self.grid[int(rng.integers(len(self.grid)))]
            self._segment_left[seed] = int(rng.geometric(1.0 / self.cfg.random_segment))
        self._segment_left[seed] -= 1
        return self._segment_pair[seed]

    def holding(self, seed: int) -> bool:
        """Seed `seed` keeps its torque pair this step (within a hold)."""
        return bool(self._held[seed])

    def step(self, states: np.ndarray, u_q: np.ndarray, rewards: np.ndarray, next_states: np.ndarray, terminal: np.ndarray, mask: np.ndarray, ended: np.ndarray | None = None) -> np.ndarray:
        """Add every seed's step to its running hold; a hold that is full, or whose episode ended,
        becomes one stored transition (where `mask` has a learning component). Returns the grid Q at
        s' (seeds, objectives, candidates) of the seeds that choose next (zeros for those holding)."""
        ended = np.asarray(terminal if ended is None else ended, dtype=bool) | np.asarray(terminal, dtype=bool)
        q_next = np.zeros((len(self.seeds), self.objectives, len(self.grid)), dtype=np.float32)
        for s in range(len(self.seeds)):
            k = self._held[s]
            if k == 0:
                self._start[s], self._action[s] = states[s], self.action_inputs(u_q[s])
                self._returns[s] = 0.0
                if self._maximin:
                    self._returns[s, SAFE] = np.inf
            if self._maximin:  # the safe column keeps the hold's least margin, not a discounted sum
                margin = min(self._returns[s, SAFE], float(rewards[s, SAFE]))
                self._returns[s] += self._powers[k] * rewards[s]
                self._returns[s, SAFE] = margin
            else:
                self._returns[s] += self._powers[k] * rewards[s]
            k += 1
            if ended[s] or k >= self.cfg.action_hold:
                if self.cfg.n_step > 1:
                    self._chain(s, np.zeros(self.objectives) if terminal[s] else self._powers[k], next_states[s], mask[s], bool(ended[s]))
                elif mask[s].any():
                    reach = np.zeros(self.objectives) if terminal[s] else self._powers[k]
                    if self._maximin and ended[s] and not terminal[s]:
                        reach = reach.copy()
                        reach[SAFE] = 0.0  # a run cut off by the time limit ends there for the safe margin
                    self.stores[s].push(states=self._start[s], actions=self._action[s], returns=self._returns[s], next_states=next_states[s], reach=reach, masks=mask[s])
                k = 0
                if not ended[s]:
                    q_next[s] = self._grid_values(s, next_states[s])
            self._held[s] = k
        return q_next

    def _chain(self, s: int, reach: np.ndarray, next_state: np.ndarray, mask: np.ndarray, ended: bool) -> None:
        """n_step: fold seed `s`'s finished hold into the holds pending before it (each gains its
        discounted rewards and bootstraps from its end), and store the oldest once it spans n holds,
        and all of them when the episode ends (an episode's last ones span fewer)."""
        pending, returns = self._pending[s], self._returns[s].copy()
        for held in pending:
            held[2] += held[3] * returns
            held[3] = held[3] * reach
            held[4] = next_state
        pending.append([self._start[s].copy(), self._action[s].copy(), returns, reach.copy(), next_state, mask.copy()])
        while pending and (ended or len(pending) >= self.cfg.n_step):
            start, action, r, rho, nxt, m = pending.popleft()
            if m.any():
                self.stores[s].push(states=start, actions=action, returns=r, next_states=nxt, reach=rho, masks=m)

    # -- fitting --------------------------------------------------------------------------------

    def set_schedule(self, trial: int, trials: int, seed: int = 0) -> None:
        """Before seed `seed`'s 0-based `trial` of `trials`: its epsilon, and a refit every fit_every trials."""
        cfg = self.cfg
        frac = trial / max(trials - 1, 1)
        self._epsilon[seed] = cfg.epsilon_start + (cfg.epsilon_end - cfg.epsilon_start) * min(frac / cfg.epsilon_fraction, 1.0)
        self._segment_left[seed] = 0  # a random trial's segment starts anew (nothing of it outlives a trial)
        if cfg.trial_streams:
            self.rngs[seed] = np.random.default_rng([self.seeds[seed], TRIAL_STREAM, trial])
        if trial > 0 and trial % cfg.fit_every == 0 and len(self.stores[seed]):
            self.refit(seed, cfg.fit_lr * (1.0 - (1.0 - cfg.fit_lr_final_factor) * frac))

    def _best_next(self, seed: int, next_states: torch.Tensor, logistic: bool = False) -> torch.Tensor:
        """max over the grid of Q(s', a) per objective (transitions, objectives), from the net as it is.

        `logistic`: by tanh(z) = 2 sigmoid(2z) - 1, the 2s and the -1 folded into the weights: the
        same values to float32's rounding at about half the cost (torch's sigmoid is about three
        times as fast as its tanh on one core, and the tanhs are most of the cost)."""
        if self.net.heads:  # one row per state, every pair's head at once
            with torch.no_grad():
                return torch.cat([self.net.values(seed, next_states[i : i + TARGET_CHUNK]).amax(dim=2) for i in range(0, len(next_states), TARGET_CHUNK)])
        layers, states = [(w.detach(), b.detach()) for w, b in self.net.layers(seed)], self.net.state_inputs
        if logistic:  # (w, b) per layer such that u_next = sigmoid(w u + b), the output w u + b
            folded = []
            for i, (w, b) in enumerate(layers):
                if i > 0:  # the input is h = 2u - 1
                    w, b = 2 * w, b - w.sum(dim=2)
                if i < len(layers) - 1:  # the pre-activation doubled
                    w, b = 2 * w, 2 * b
                folded.append((w, b))
            layers = folded
        squash = torch.Tensor.sigmoid_ if logistic else torch.Tensor.tanh_
        w0, b0 = layers[0]
        grid_part = (torch.from_numpy(self._grid_actions) @ w0[:, :, states:].transpose(1, 2) + b0.unsqueeze(1)).unsqueeze(1)  # (G, 1, C, H)
        out = []
        for i in range(0, len(next_states), TARGET_CHUNK):
            chunk = next_states[i : i + TARGET_CHUNK]
            n, c = len(chunk), grid_part.shape[2]
            h = squash(torch.matmul(chunk, w0[:, :, :states].transpose(1, 2)).unsqueeze(2) + grid_part)  # (G, n, C, H)
            h = h.reshape(h.shape[0], n * c, -1)  # one matrix product per group and layer
            for j, (w, b) in enumerate(layers[1:], start=2):
                h = torch.baddbmm(b.unsqueeze(1), h, w.transpose(1, 2))
                if j < len(layers):
                    squash(h)
            q = h.view(h.shape[0], n, c, -1).permute(1, 2, 0, 3).reshape(n, c, -1) * self.net.out_std[seed] + self.net.out_mean[seed]  # (n, C, objectives)
            out.append(q.amax(dim=1))
        return torch.cat(out)

    def targets(self, seed: int, rows: torch.Tensor | None = None) -> torch.Tensor:
        """The backed-up targets (transitions, objectives) of seed `seed`'s stored transitions `rows`
        (None: the whole store, by tanh as the net; rows: by the logistic form), from the net as it is."""
        store = self.stores[seed]
        returns, reach = torch.from_numpy(store.filled("returns")), torch.from_numpy(store.filled("reach"))
        next_states = torch.from_numpy(store.filled("next_states"))
        if rows is None:
            return backup(returns, reach, self._best_next(seed, next_states), self._kinds)
        return backup(returns[rows], reach[rows], self._best_next(seed, next_states[rows], logistic=True), self._kinds)

    def refit(self, seed: int, lr: float) -> None:
        """fit_iterations rounds of fitted Q-iteration on seed `seed`'s store: each draws its
        minibatches, computes their targets from the net as it stands at the round's start (of the
        whole store, or with `fit_targets` drawn or pool of the transitions drawn only), standardises the
        outputs on those targets and takes the optimiser's steps."""
        began = time.perf_counter()
        cfg, store, net = self.cfg, self.stores[seed], self.net.nets[seed]
        states, actions = store.filled("states"), store.filled("actions")

        def net_inputs(rows: np.ndarray | None) -> tuple[torch.Tensor, torch.Tensor | None]:
            """The net's inputs of the store's `rows` (None: all) and, with heads, each row's grid pair
            (the state in; the stored pair picks the head): built for the rows a round uses only."""
            s, a = (states, actions) if rows is None else (states[rows], actions[rows])
            if self.net.heads:
                return torch.from_numpy(s), torch.from_numpy(self.pair_indices(a))
            return torch.from_numpy(np.concatenate([s, a], axis=1)), None

        masks = torch.from_numpy(store.filled("masks"))
        n, rng, mode = len(store), self.fit_rngs[seed], cfg.fit_targets
        if mode == "store":
            inputs, pairs = net_inputs(None)
        counts = masks.sum(0)  # over the whole store: a component with nothing to learn is one with no stored transition
        for _ in range(cfg.fit_iterations):
            if mode == "pool" and n > cfg.fit_target_pool:  # the minibatches draw from a pool drawn afresh
                pool = np.sort(rng.choice(n, size=cfg.fit_target_pool, replace=False))
                draws = [pool[rng.integers(0, len(pool), size=cfg.fit_batch_size)] for _ in range(cfg.fit_batches)]
            else:
                draws = [rng.integers(0, n, size=cfg.fit_batch_size) for _ in range(cfg.fit_batches)]  # the stream as drawn batch by batch
            if mode != "store":
                unique, positions = np.unique(np.concatenate(draws), return_inverse=True)
                rows = torch.from_numpy(unique)
                batches = torch.from_numpy(positions.reshape(cfg.fit_batches, cfg.fit_batch_size))
                (x, p_all), m_all = net_inputs(unique), masks[rows]
            else:
                rows, batches, x, m_all, p_all = None, [torch.from_numpy(d) for d in draws], inputs, masks, pairs
            with torch.no_grad():
                targets = self.targets(seed, rows)
                if cfg.fit_normalise_targets:
                    seen = m_all.sum(0)
                    mean = (targets * m_all).sum(0) / seen.clamp(min=1)
                    var = (((targets - mean) ** 2) * m_all).sum(0) / seen.clamp(min=1)
                    std = var.sqrt().clamp(min=1e-3)
                    keep = seen == 0  # a component with nothing to learn here keeps its units
                    mean = torch.where(keep, self.net.out_mean[seed], mean)
                    std = torch.where(keep, self.net.out_std[seed], std)
                    self.net.restandardise(seed, mean, std)
                scaled = (targets - self.net.out_mean[seed]) / self.net.out_std[seed]
            optimiser = torch.optim.Adam(net.parameters(), lr=lr)
            td = torch.zeros(self.objectives)
            for b in range(cfg.fit_batches):
                idx = batches[b]
                m = m_all[idx]
                error = self.net.fit_outputs(seed, x[idx], p_all[idx] if p_all is not None else None) - scaled[idx]
                if cfg.fit_loss == "huber":
                    per = torch.nn.functional.huber_loss(error, torch.zeros_like(error), reduction="none", delta=1.0)
                else:
                    per = 0.5 * error**2
                loss = (per * m).sum() / m.sum().clamp(min=1)
                optimiser.zero_grad(set_to_none=True)
                loss.backward()
                optimiser.step()
                if b == cfg.fit_batches - 1:
                    td = ((error.detach().abs() * m).sum(0) / m.sum(0).clamp(min=1)) * self.net.out_std[seed]
        self._fit_td[seed] = np.where(counts.numpy() > 0, td.numpy(), np.nan)
        self._acting[seed] = self._numpy_weights(seed)
        self.fit_seconds += time.perf_counter() - began

    def pair_indices(self, actions: np.ndarray) -> np.ndarray:
        """The grid pair (index) of each stored action input (rows, 2): the nearest, exact for grid pairs."""
        out = np.empty(len(actions), dtype=np.int64)
        for i in range(0, len(actions), 65_536):
            chunk = actions[i : i + 65_536]
            out[i : i + len(chunk)] = ((chunk[:, None, :] - self._grid_actions[None]) ** 2).sum(2).argmin(1)
        return out

    def take_td_error(self, seed: int = 0) -> np.ndarray:
        """Seed `seed`'s mean |target - Q| per component on the last refit's last minibatch (NaN where
        there was none since the last call)."""
        out, self._fit_td[seed] = self._fit_td[seed], np.full(self.objectives, np.nan)
        return out

    # -- checkpoints ----------------------------------------------------------------------------

    def state_dict(self, seed: int = 0) -> dict:
        """One seed's net, store and random streams (checkpoints are written between trials, when no hold runs)."""
        return {
            "net": self.net.parameters(seed),
            "store": self.stores[seed].state_dict(),
            "rng": self.rngs[seed].bit_generator.state,
            "fit_rng": self.fit_rngs[seed].bit_generator.state,
        }

    def load_net(self, params: dict, seed: int = 0) -> None:
        self.net.load_parameters(params, seed)
        self._acting[seed] = self._numpy_weights(seed)

    def load_state_dict(self, state: dict, seed: int = 0) -> None:
        self.net.load_parameters(state["net"], seed)
        self.rngs[seed].bit_generator.state = state["rng"]
        if "store" in state:
            self.stores[seed].load_state_dict(state["store"])
            self.fit_rngs[seed].bit_generator.state = state["fit_rng"]
        self._acting[seed] = self._numpy_weights(seed)
