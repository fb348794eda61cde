"""Pareto-front maths on points to be minimised: the simplex grid of weight vectors, the
non-dominated set, and the exact hypervolume (moocore). Pure numpy, nothing of runs or rollouts."""

from __future__ import annotations

import itertools

import numpy as np

METRICS = ("time_s", "energy", "exposure_m")


EXTRA_METRICS = ("danger_time_s", "min_danger_distance_m")  # reported beside the objectives, not part of the front


METRIC_LABELS = {"time_s": "time [s]", "energy": "energy [torque s]", "exposure_m": "danger exposure [m at the edge]"}


REFERENCE_FACTOR = 1.1


def simplex_weights(divisions: int) -> list[tuple[float, float, float]]:
    """Every (w_e, w_h, w_s) with entries k / divisions summing to 1."""
    out = []
    for i, j in itertools.product(range(divisions + 1), repeat=2):
        if i + j <= divisions:
            out.append((i / divisions, j / divisions, (divisions - i - j) / divisions))
    return out


def non_dominated(points: np.ndarray) -> np.ndarray:
    """Mask of the rows no other row dominates (<= in every metric, < in one); minimisation."""
    points = np.asarray(points, dtype=float)
    keep = np.ones(len(points), dtype=bool)
    for i, p in enumerate(points):
        dominated = np.all(points <= p, axis=1) & np.any(points < p, axis=1)
        keep[i] = not dominated.any()
    return keep


def hypervolume(points: np.ndarray, reference: np.ndarray) -> float:
    """Exact hypervolume of `points` (minimised) against `reference`, every axis divided by it; points
    beyond the reference in any axis add nothing."""
    import moocore

    points = np.asarray(points, dtype=float)
    reference = np.asarray(reference, dtype=float)
    if len(points) == 0:
        return 0.0
    scaled = points / reference
    inside = np.all(scaled < 1.0, axis=1)
    if not inside.any():
        return 0.0
    return float(moocore.hypervolume(scaled[inside], ref=np.ones(points.shape[1])))
