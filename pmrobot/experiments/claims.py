"""What learning adds, read from an evaluation's metrics (no torch): each behaviour against the best
constant torque pair on its controller (`pmrobot.experiments.baselines` finds it), on the
behaviour's own objective. Own objectives (among the rollouts that arrive, those without a collision
first): energy, the least energy; hasty, the least time; safe, the least time in danger, then the
largest minimum distance from it."""

from __future__ import annotations

from pmrobot.env.rewards import OBJECTIVES

PREFIX = "constant_"
"""evaluation rows of the baselines: constant_energy, constant_hasty, constant_safe"""


def own_score(behaviour: str, m: dict) -> tuple:
    """Sort key on the behaviour's own objective, smaller is better; not arriving is worst, then colliding."""
    if behaviour == "energy":
        own = (m["energy"],)
    elif behaviour == "hasty":
        own = (m["time_s"],)
    else:
        own = (m["danger_time_s"], -m["min_danger_distance_m"])
    return (not m["reached"], m["collisions"] > 0, *own)


def beats(behaviour: str, learned: dict, baseline: dict) -> bool:
    """Whether the learned behaviour is strictly better than the baseline on its own objective (and arrives)."""
    return learned["reached"] and own_score(behaviour, learned) < own_score(behaviour, baseline)


def learning_claims(behaviours: dict[str, dict]) -> dict[str, bool]:
    """'<behaviour>_beats_best_constant' for each behaviour whose baseline was evaluated."""
    return {f"{b}_beats_best_constant": beats(b, behaviours[b], behaviours[PREFIX + b]) for b in OBJECTIVES if PREFIX + b in behaviours}


def learning_margins(behaviours: dict[str, dict]) -> dict[str, float]:
    """What learning adds over the best constant, positive where it helps: energy saved [%], time saved
    [s], extra minimum distance from danger [m] and danger time saved [s] (NaN where not evaluated)."""
    nan = float("nan")
    e, h, s = (behaviours.get(PREFIX + b) for b in OBJECTIVES)
    return {
        "energy_over_constant_pct": nan if e is None else 100 * (e["energy"] - behaviours["energy"]["energy"]) / e["energy"],
        "hasty_over_constant_s": nan if h is None else h["time_s"] - behaviours["hasty"]["time_s"],
        "safe_over_constant_m": nan if s is None else behaviours["safe"]["min_danger_distance_m"] - s["min_danger_distance_m"],
        "safe_danger_time_saved_s": nan if s is None else s["danger_time_s"] - behaviours["safe"]["danger_time_s"],
    }
