"""Statistics across runs: medians that count 'never' as latest, Student's t intervals at every n."""

import numpy as np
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


def test_the_aggregates_of_the_room_closed_are_rliables():
    """IQM over worlds and seeds with its stratified bootstrap interval, and the probability of improvement."""
    pytest.importorskip("rliable", reason="the stats extra (rliable) is not installed")
    from pmrobot.experiments.campaigns.report import aggregate_lines

    rng = np.random.default_rng(0)
    better = {w: list(0.6 + 0.01 * rng.standard_normal(5)) for w in ("paper", "gap", "large")}
    worse = {w: list(0.1 + 0.01 * rng.standard_normal(5)) for w in ("paper", "gap", "large")}
    lines = aggregate_lines({"learned-safe_backup=maximin": {"safe": better}, "learned": {"safe": {**worse, "gap": [None] + worse["gap"][1:]}}}, reps=200)
    text = "\n".join(lines)
    assert "| learned-safe_backup=maximin | safe | 3 | 5 | +0.60 [" in text
    assert "| learned | safe | 2 | 5 | +0.10 [" in text and "| gap |" in text, "a world with a missing value is left out and named"
    assert "P(first arm > second arm)" not in text, "different worlds: no paired comparison"
    lines = aggregate_lines({"a": {"safe": better}, "b": {"safe": worse}}, reps=200)
    assert "| safe: a over b | 1.00 [1.00, 1.00] |" in lines
    assert lines == aggregate_lines({"a": {"safe": better}, "b": {"safe": worse}}, reps=200), "deterministic"
