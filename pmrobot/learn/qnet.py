"""The vector Q-net (paper §3.1, eqs. 2-4): one sigmoid network per objective, as stacked tensors.

Component k scores a state and a candidate torque pair:
`Q_k(s, a) = sum_i w2[k, i] * sigmoid(b1[k, i] + W1[k, i] . [s, a])`, 16 inputs (14 state, 2 torque)
-> 50 hidden -> 1, no output bias. Every tensor has a leading seed axis (independent learners
trained side by side; one seed is a seed axis of length 1) and an objective axis.

The TD gradient of these
small networks is written out by hand (`sgd_step`), checked against autograd in the tests; it avoids
autograd's bookkeeping on every step. One batched matrix product over input columns gives the
pre-activations at the transition's (s, a) and at s' with every candidate of the action grid,
since all use the same weights; torch's per-operation overhead, not arithmetic, is the cost here.
"""

from __future__ import annotations

import math

import torch

STATE_INPUTS = 14
"""the paper's state inputs; the environment's `danger_inputs` adds two"""
ACTION_INPUTS = 2
INPUTS = STATE_INPUTS + ACTION_INPUTS


SIMD_ALIGN = 64
"""elements: each seed's share of a sigmoid's input is a multiple of this (see `VectorQNet.columns`)"""


class VectorQNet:
    """Parameters: `w1` (seeds, objectives, hidden, 16), `b1` and `w2` (seeds, objectives, hidden)."""

    def __init__(self, objectives: int = 3, hidden: int = 50, init_scale: float = 0.1, seeds: tuple[int, ...] = (0,), state_inputs: int = STATE_INPUTS):
        self.state_inputs = state_inputs
        self.inputs = state_inputs + ACTION_INPUTS
        parts = [self._initial(objectives, hidden, init_scale, seed, state_inputs) for seed in seeds]
        self.w1 = torch.stack([p[0] for p in parts]).contiguous()
        self.b1 = torch.stack([p[1] for p in parts]).contiguous()
        self.w2 = torch.stack([p[2] for p in parts]).contiguous()
        s, o, h = self.w2.shape
        # Views of the same storage, shaped for the batched products (in-place updates keep them valid).
        self._w1_rows = self.w1.view(s, o * h, self.inputs)
        self._b1_rows = self.b1.view(s, o * h, 1)
        self._w2_rows = self.w2.unsqueeze(2)  # (s, o, 1, h)

    @staticmethod
    def _initial(objectives: int, hidden: int, init_scale: float, seed: int, state_inputs: int) -> tuple[torch.Tensor, ...]:
        """One seed's initial weights, uniform in [-init_scale, init_scale] (drawn in a fixed order)."""
        g = torch.Generator().manual_seed(seed)

        def uniform(*size: int) -> torch.Tensor:
            return (torch.rand(*size, generator=g, dtype=torch.float32) * 2 - 1) * init_scale

        w1s = uniform(objectives, hidden, state_inputs)
        w1a = uniform(objectives, hidden, ACTION_INPUTS)
        b1, w2 = uniform(objectives, hidden), uniform(objectives, hidden)
        return torch.cat([w1s, w1a], dim=-1), b1, w2

    @property
    def seeds(self) -> int:
        return self.w2.shape[0]

    @property
    def objectives(self) -> int:
        return self.w2.shape[1]

    @property
    def hidden(self) -> int:
        return self.w2.shape[2]

    # -- one seed's parameters, in the saved format -----------------------------------------

    def parameters(self, seed: int = 0) -> dict[str, torch.Tensor]:
        """Seed `seed`'s tensors: w1s (objectives, hidden, 14), w1a (.., 2), b1, w2 (objectives, hidden)."""
        w1 = self.w1[seed]
        return {
            "w1s": w1[..., : self.state_inputs].clone(),
            "w1a": w1[..., self.state_inputs :].clone(),
            "b1": self.b1[seed].clone(),
            "w2": self.w2[seed].clone(),
        }

    def load_parameters(self, params: dict[str, torch.Tensor], seed: int = 0) -> None:
        self.w1[seed] = torch.cat([params["w1s"], params["w1a"]], dim=-1)
        self.b1[seed] = params["b1"]
        self.w2[seed] = params["w2"]

    def copy(self) -> VectorQNet:
        """Another net with these weights (a target network)."""
        other = VectorQNet(self.objectives, self.hidden, 0.0, tuple(range(self.seeds)), self.state_inputs)
        other.follow(self, 1.0)
        return other

    def follow(self, net: VectorQNet, tau: float) -> None:
        """Polyak averaging towards `net`: every weight w <- (1 - tau) w + tau w_net (in place)."""
        for mine, theirs in ((self.w1, net.w1), (self.b1, net.b1), (self.w2, net.w2)):
            if tau == 1.0:
                mine.copy_(theirs)
            else:
                mine.lerp_(theirs, tau)

    # -- forward ----------------------------------------------------------------------------

    def columns(self, needed: int) -> int:
        """How many input columns to pass to `forward` for `needed` of them: padded so that each
        seed's share of the hidden layer is a multiple of SIMD_ALIGN elements. Vectorised kernels
        compute a buffer's tail with scalar code whose exp rounds differently; aligned shares make a
        seed's values independent of how many seeds share the tensors."""
        step = SIMD_ALIGN // math.gcd(self.objectives * self.hidden, SIMD_ALIGN)
        return -(-needed // step) * step

    def forward(self, inputs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Hidden activations (seeds, objectives, hidden, k) and Q (seeds, objectives, k) of every
        objective for input columns (seeds, 16, k) of [state, action] each."""
        s, o, h = self.w2.shape
        hidden = torch.baddbmm(self._b1_rows, self._w1_rows, inputs).sigmoid_().view(s, o, h, -1)
        return hidden, torch.matmul(self._w2_rows, hidden).squeeze(2)

    def q(self, states: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Q of every objective for one (state, action) per seed: (seeds, objectives) from (seeds, 14), (seeds, 2)."""
        inputs = torch.zeros(self.seeds, self.inputs, self.columns(1))
        inputs[:, :, 0] = torch.cat([states, actions], dim=1)
        return self.forward(inputs)[1][..., 0]

    # -- learning ---------------------------------------------------------------------------

    def sgd_batch(self, hidden: torch.Tensor, inputs: torch.Tensor, step: torch.Tensor) -> None:
        """`sgd_step` for B transitions per seed at once: `hidden` (seeds, objectives, hidden, B),
        `inputs` (seeds, 16, B), `step` (seeds, objectives, B); the B gradients are summed."""
        d_pre = step.unsqueeze(2) * self.w2.unsqueeze(-1) * hidden * (1 - hidden)  # before w2 moves
        self.w2.add_(torch.einsum("sob,sohb->soh", step, hidden))
        self.b1.add_(d_pre.sum(-1))
        self.w1.add_(torch.einsum("sohb,sib->sohi", d_pre, inputs))

    def sgd_step(self, hidden: torch.Tensor, inputs: torch.Tensor, step: torch.Tensor) -> None:
        """Move each seed's component k by `step[s, k]` (lr x TD error, 0 where it does not learn)
        along dQ_k/dθ_k at `inputs` (seeds, 16), whose hidden activations are `hidden` (seeds,
        objectives, hidden): one SGD step of 0.5 (target - Q)^2, gradients written out by hand."""
        step = step.unsqueeze(-1)  # (seeds, objectives, 1)
        d_pre = step * self.w2 * hidden * (1 - hidden)  # lr Δ dQ/d(pre-activation), before w2 moves
        self.w2.addcmul_(step, hidden)
        self.b1.add_(d_pre)
        self.w1.addcmul_(d_pre.unsqueeze(-1), inputs.view(self.seeds, 1, 1, self.inputs))  # elementwise: alike for any seed count
