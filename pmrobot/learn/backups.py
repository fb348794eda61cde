"""The Bellman backups the learners fit each objective's Q to, one function per kind, and the safe
objective's margin signal.

- `sum`: the return, `R + reach · max_a Q(s', a)`, where `R` is the discounted sum of the rewards
  over the transition and `reach` is gamma to the power of its steps (0 where it ends the episode).
  Every objective's backup today, and the paper's.
- `maximin`: the discounted safety Bellman equation (Fisac, Lugovoy, Rubies-Royo, Ghosh & Tomlin,
  "Bridging Hamilton-Jacobi Safety Analysis and Reinforcement Learning", ICRA 2019). The value of a
  state is the least safety margin still to come, so the backup is a min, not a sum:
  `(1 - reach) · m + reach · min(m, max_a Q(s', a))`, and `m` where the transition ends the episode,
  with `m` the least margin over the transition's steps. As `reach` goes to 1 it is the minimum over
  the whole route: the safe score's nearest approach to danger, which a sum of per-step prices
  ranks only indirectly.

Both learners take their targets from `backup`: the online learner per control step, the fitted one
per stored transition at every refit. The margin of a step is computed in the rollouts, from what
the environment reports (the danger distance and whether a contact began), by `safe_margin`; the
environment's reward vector stays additive for every other client.
"""

from __future__ import annotations

import numpy as np

SAFE = 2
"""the safe objective's index (OBJECTIVES order: energy, hasty, safe)"""


def backup_kinds(safe_backup: str, objectives: int) -> tuple[str, ...]:
    """Each objective's backup: 'sum' for all but the safe one, which takes `safe_backup`."""
    return tuple(safe_backup if k == SAFE else "sum" for k in range(objectives))


def sum_backup(returns, reach, best):
    """R + reach · max_a Q(s', a) (reach 0: the transition ends the episode)."""
    return returns + reach * best


def maximin_backup(margin, reach, best):
    """(1 - reach) · m + reach · min(m, max_a Q(s', a)); m where reach is 0."""
    lower = margin.minimum(best) if hasattr(margin, "minimum") else np.minimum(margin, best)  # a torch tensor, or numpy
    return (1.0 - reach) * margin + reach * lower


def backup(returns, reach, best, kinds: tuple[str, ...]):
    """Every objective's target (rows, objectives): column k by the backup `kinds[k]` ('sum' or
    'maximin'; for 'maximin' column k of `returns` holds the transition's least margin). numpy arrays
    or torch tensors alike."""
    targets = sum_backup(returns, reach, best)
    for k, kind in enumerate(kinds):
        if kind == "maximin":
            targets[:, k] = maximin_backup(returns[:, k], reach[:, k], best[:, k])
    return targets


def safe_margin(danger_distance: float, contact_began: bool, cap_m: float, contact_margin: float, depth: float = 0.0, inside_depth: float = 0.0) -> float:
    """One step's safety margin: the distance from danger, capped at `cap_m` (so that beyond it every
    route is as safe); inside danger minus `inside_depth` times the `depth` (how far inside), so that
    with 1 it is a signed distance; and `contact_margin` on a step whose contact with an obstacle or
    wall begins."""
    if contact_began:
        return contact_margin
    return -inside_depth * depth if danger_distance <= 0.0 else min(danger_distance, cap_m)
