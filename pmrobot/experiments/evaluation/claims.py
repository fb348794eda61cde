"""What learning adds, read from an evaluation's metrics (no torch): each behaviour against the best
constant torque pair on its controller (`pmrobot.experiments.evaluation.baselines` finds it), on the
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


MARGINS = {"energy": 2.0, "hasty": 5.0, "safe": 0.5}
"""what counts as learning that matters, on each behaviour's own objective: energy and time saved [%]
over the best constant, and for safe 0.5 m more of minimum distance from danger or 0.5 s less in it"""


def by_margin(behaviour: str, learned: dict, reference: dict, sign: int = 1) -> bool:
    """Whether `learned` (arriving, with no more contacts) is better than `reference` on its own
    objective by MARGINS (sign 1), or at most MARGINS worse (sign -1: within the margin of it)."""
    if not learned["reached"] or learned["collisions"] > reference.get("collisions", 0):
        return False
    m = MARGINS[behaviour]
    if behaviour == "energy":
        return 100 * (reference["energy"] - learned["energy"]) / reference["energy"] >= sign * m
    if behaviour == "hasty":
        return 100 * (reference["time_s"] - learned["time_s"]) / reference["time_s"] >= sign * m
    farther = learned["min_danger_distance_m"] - reference["min_danger_distance_m"]
    less_in = reference["danger_time_s"] - learned["danger_time_s"]
    if sign > 0:  # less time in danger by the margin, or no more of it and farther by the margin
        return less_in >= m or (less_in >= 0 and farther >= m)
    return less_in >= -m and farther >= -m  # within the margin on both


RULE = "beats_constant_or_near_optimum"
"""the bar's rule, a flag of its own per behaviour: `<b>_beats_constant_or_near_optimum` holds where the
behaviour beats its best constant by MARGINS (`<b>_beats_best_constant_by_margin`) or is within MARGINS
of the reference optimum (`<b>_within_margin_of_optimum`), whichever half it is"""


def learning_claims(behaviours: dict[str, dict], optimum: dict | None = None) -> dict[str, bool]:
    """For each behaviour whose baseline was evaluated: '<b>_beats_best_constant_at_all' (by any
    margin), '<b>_beats_best_constant_by_margin' (by MARGINS, nothing else), and where the reference
    optimum's figure for that objective is known (`optimum`, a summary of
    `pmrobot.experiments.optimum.gaps`) '<b>_within_margin_of_optimum'; then the bar's rule
    '<b>_beats_constant_or_near_optimum' (RULE): either of the two."""
    out = {}
    for b in OBJECTIVES:
        if PREFIX + b not in behaviours:
            continue
        learned, constant = behaviours[b], behaviours[PREFIX + b]
        out[f"{b}_beats_best_constant_at_all"] = beats(b, learned, constant)
        out[f"{b}_beats_best_constant_by_margin"] = beaten = by_margin(b, learned, constant)
        near = False
        if optimum is not None and b in optimum:
            out[f"{b}_within_margin_of_optimum"] = near = by_margin(b, learned, optimum[b], sign=-1)
        out[f"{b}_{RULE}"] = beaten or near
    return out


def bar_halves(claims: dict[str, bool]) -> dict[str, str]:
    """Which half of the bar's rule held per behaviour: 'by margin', 'near the optimum', 'both' or 'neither'."""
    out = {}
    for b in OBJECTIVES:
        if f"{b}_{RULE}" not in claims:
            continue
        beaten, near = claims[f"{b}_beats_best_constant_by_margin"], claims.get(f"{b}_within_margin_of_optimum", False)
        out[b] = "both" if beaten and near else "by margin" if beaten else "near the optimum" if near else "neither"
    return out


def room_closed(behaviours: dict[str, dict], optimum: dict | None) -> dict[str, float | None]:
    """Per behaviour, the share of the gap from its best constant to the reference optimum that it
    closed on its own objective: 0 is the constant, 1 the optimum, negative worse than the constant
    (the field's normalised score). Energy and hasty by energy and time; safe by the minimum distance
    from danger, or by the time in danger where the optimum's distance is 0. None where a row does not
    arrive, where no optimum is known, or where the constant leaves no room (within 1e-9 of the optimum)."""
    out: dict[str, float | None] = {}
    for b in OBJECTIVES:
        learned, constant = behaviours.get(b), behaviours.get(PREFIX + b)
        if learned is None or constant is None:
            continue
        best = (optimum or {}).get(b)
        if best is None or not (learned["reached"] and constant["reached"]):
            out[b] = None
            continue
        if b == "energy":
            gained, room = constant["energy"] - learned["energy"], constant["energy"] - best["energy"]
        elif b == "hasty":
            gained, room = constant["time_s"] - learned["time_s"], constant["time_s"] - best["time_s"]
        elif best["min_danger_distance_m"] > 0:
            gained, room = learned["min_danger_distance_m"] - constant["min_danger_distance_m"], best["min_danger_distance_m"] - constant["min_danger_distance_m"]
        else:
            gained, room = constant["danger_time_s"] - learned["danger_time_s"], constant["danger_time_s"] - best["danger_time_s"]
        out[b] = round(gained / room, 4) if room > 1e-9 else None
    return out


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
