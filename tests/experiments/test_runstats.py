"""Statistics across runs: medians that count 'never' as latest, Student's t intervals at every n."""

import pytest


def test_median_trials_counts_never_as_latest_and_ci95_uses_students_t():
    import numpy as np

    from pmrobot.experiments.campaigns.runstats import median_trials
    from pmrobot.experiments.evaluation.stats import ci95

    assert median_trials([0, 30, None, 90]) == "60"
    assert median_trials([0, None, None]) == "never"
    assert median_trials([None, 10, 20]) == "20"
    values = np.array([1.0, 2.0, 3.0, 4.0])
    assert float(ci95(values)) == pytest.approx(3.1824 * values.std(ddof=1) / 2, rel=1e-4)
    assert float(ci95(np.array([5.0]))) == 0.0
    wide = np.arange(41.0)  # 40 degrees of freedom: t is 2.021, not the normal 1.96
    assert float(ci95(wide)) == pytest.approx(2.0211 * wide.std(ddof=1) / np.sqrt(41), rel=1e-4)
