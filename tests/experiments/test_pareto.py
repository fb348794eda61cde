"""The Pareto view: fronts and hypervolumes by hand and against pymoo, and pmrobot pareto on a trained run."""

import json

import numpy as np
import pytest

from pmrobot.cli import main
from pmrobot.learn.config import TrainConfig


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    from pmrobot.learn.training import train

    folder = tmp_path_factory.mktemp("sel") / "run"
    train("paper", TrainConfig(trials=3, eval_every=0), folder)
    return folder


def test_pareto_writes_the_figure_and_json_with_the_hypervolume(run, tmp_path, capsys):
    rules = tmp_path / "near.yaml"
    rules.write_text("rules:\n  - {when: 'danger_distance < 1', use: safe}\n  - {use: hasty}\n")
    figure = tmp_path / "front.png"
    assert main(["pareto", str(run), "--weights-grid", "2", "--rules", str(rules), "-o", str(figure), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert figure.stat().st_size > 10_000
    points = result["runs"][0]["points"]
    kinds = [p["kind"] for p in points]
    assert kinds.count("behaviour") == 3 and kinds.count("controller") == 1 and kinds.count("rules") == 1
    assert kinds.count("weights") == 3  # the grid of 2 divisions has 6 vectors; its 3 vertices are the behaviours
    q = result["methods"]["vector Q-net"]
    assert q["seeds"] == [0] and 0.0 <= q["hypervolume_mean"] <= 1.0
    reached = np.array([[p[k] for k in result["metrics"]] for p in points if p["reached"]])
    np.testing.assert_allclose(list(result["reference_point"].values()), 1.1 * reached.max(axis=0))
    # the shipped optimum of the paper world stands beside the fronts, outside every hypervolume
    optima = {p["label"]: p for p in result["references"] if p["kind"] == "optimum"}
    assert set(optima) == {"optimum_energy", "optimum_hasty", "optimum_safe"}
    assert optima["optimum_hasty"]["time_s"] <= min(p["time_s"] for p in points if p["reached"])


def test_pareto_front_and_hypervolume_against_hand_cases():
    from pmrobot.experiments.fronts.pareto import hypervolume, non_dominated, simplex_weights

    points = np.array([[1.0, 1.0, 1.0], [0.5, 2.0, 1.0], [1.0, 1.0, 2.0], [2.0, 2.0, 2.0]])
    assert non_dominated(points).tolist() == [True, True, False, False]
    assert hypervolume(np.array([[0.5, 0.5, 0.5]]), np.ones(3)) == pytest.approx(0.125)
    two = np.array([[0.5, 0.5, 0.5], [0.2, 0.8, 0.4]])
    assert hypervolume(two, np.ones(3)) == pytest.approx(0.125 + 0.096 - 0.05)
    assert hypervolume(np.array([[2.0, 0.1, 0.1]]), np.ones(3)) == 0.0  # beyond the reference
    assert len(simplex_weights(4)) == 15 and all(sum(w) == pytest.approx(1) for w in simplex_weights(4))


def test_hypervolume_agrees_with_pymoo():
    pymoo_hv = pytest.importorskip("pymoo.indicators.hv", reason="pymoo is not installed (pip install -e '.[morl]')")
    from pmrobot.experiments.fronts.pareto import hypervolume, non_dominated

    rng = np.random.default_rng(0)
    for _ in range(5):
        points = rng.uniform(0.1, 1.0, size=(20, 3))
        front = points[non_dominated(points)]
        reference = np.array([1.1, 1.2, 1.3])
        expected = pymoo_hv.HV(ref_point=np.ones(3))(front / reference)
        assert hypervolume(front, reference) == pytest.approx(expected, rel=1e-12)
