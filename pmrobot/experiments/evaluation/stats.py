"""The interval every read-out quotes: the 95 % confidence interval of a mean over seeds or pairs."""

from __future__ import annotations

import numpy as np


def ci95(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """Half-width of the 95 % confidence interval of the mean (Student's t); 0 for one value."""
    from scipy.stats import t as student

    n = values.shape[axis]
    if n < 2:
        return np.zeros_like(values.mean(axis))
    return student.ppf(0.975, n - 1) * values.std(axis, ddof=1) / np.sqrt(n)
