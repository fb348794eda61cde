"""The vector Q-net (paper §3.1, eqs. 2-4): one sigmoid network per objective, as stacked tensors.

Component k scores a state and a candidate torque pair:
`Q_k(s, a) = sum_i w2[k, i] * sigmoid(b1[k, i] + W1s[k, i] . s + W1a[k, i] . a)`, 16 inputs (14 state,
2 torque) -> 50 hidden -> 1, no output bias. Every tensor has a leading objective axis.

The action enters the first layer linearly, so `state_part(s)` — the state's share of the hidden
pre-activation — is computed once per step and shared by every candidate on the action grid.
The TD gradient of these small networks is written out by hand (`gradients`), checked against
autograd in the tests; it avoids autograd's bookkeeping on every step.
"""

from __future__ import annotations

import torch

STATE_INPUTS = 14
ACTION_INPUTS = 2


class VectorQNet:
    def __init__(self, objectives: int = 3, hidden: int = 50, init_scale: float = 0.1, seed: int = 0):
        g = torch.Generator().manual_seed(seed)
        shape = (objectives, hidden)

        def uniform(*size: int) -> torch.Tensor:
            return (torch.rand(*size, generator=g, dtype=torch.float32) * 2 - 1) * init_scale

        self.w1s = uniform(*shape, STATE_INPUTS)  # (objectives, hidden, 14)
        self.w1a = uniform(*shape, ACTION_INPUTS)  # (objectives, hidden, 2)
        self.b1 = uniform(*shape)  # (objectives, hidden), the paper's w_oi
        self.w2 = uniform(*shape)  # (objectives, hidden)

    @property
    def objectives(self) -> int:
        return self.w2.shape[0]

    def parameters(self) -> dict[str, torch.Tensor]:
        return {"w1s": self.w1s, "w1a": self.w1a, "b1": self.b1, "w2": self.w2}

    def load_parameters(self, params: dict[str, torch.Tensor]) -> None:
        for name, value in params.items():
            setattr(self, name, value.clone())

    # -- forward ----------------------------------------------------------------------------

    def state_part(self, state: torch.Tensor) -> torch.Tensor:
        """b1 + W1s s: (objectives, hidden) for a state (14,)."""
        return self.b1 + self.w1s @ state

    def q_grid(self, state_part: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Q of every objective for every candidate: (objectives, candidates) from actions (candidates, 2)."""
        pre = state_part.unsqueeze(1) + actions @ self.w1a.transpose(1, 2)  # (objectives, candidates, hidden)
        return (torch.sigmoid(pre) * self.w2.unsqueeze(1)).sum(-1)

    def q(self, state: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Q of every objective for one (state, action): (objectives,)."""
        return self.q_grid(self.state_part(state), action.unsqueeze(0))[:, 0]

    # -- learning ---------------------------------------------------------------------------

    def gradients(self, state: torch.Tensor, action: torch.Tensor) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
        """Q(s, a) per objective and dQ_k/dθ_k for each parameter tensor (same shapes as the parameters)."""
        hidden = torch.sigmoid(self.state_part(state) + self.w1a @ action)  # (objectives, hidden)
        q = (hidden * self.w2).sum(-1)
        d_pre = self.w2 * hidden * (1 - hidden)  # (objectives, hidden)
        grads = {
            "w2": hidden,
            "b1": d_pre,
            "w1s": d_pre.unsqueeze(-1) * state,  # (objectives, hidden, 14)
            "w1a": d_pre.unsqueeze(-1) * action,  # (objectives, hidden, 2)
        }
        return q, grads

    def td_update(self, state: torch.Tensor, action: torch.Tensor, target: torch.Tensor, lr: float, mask: torch.Tensor) -> torch.Tensor:
        """One SGD step of 0.5 (target_k - Q_k(s, a))^2 on each component k where mask[k] is 1.

        Returns the TD errors Δ (objectives,) before the step.
        """
        q, grads = self.gradients(state, action)
        delta = target - q
        step = lr * delta * mask  # (objectives,)
        self.w2 += step.unsqueeze(-1) * grads["w2"]
        self.b1 += step.unsqueeze(-1) * grads["b1"]
        self.w1s += step.view(-1, 1, 1) * grads["w1s"]
        self.w1a += step.view(-1, 1, 1) * grads["w1a"]
        return delta
