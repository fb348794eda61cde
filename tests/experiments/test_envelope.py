"""The MORL peer: MORL-Baselines' Envelope Q-learning on WorldEnv (the morl extra), a smoke run."""

import json

import numpy as np
import pytest

from pmrobot.cli import main
from tests.paths import ROOT

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore:.*reward returned by `step\\(\\)` must be a float")


def test_envelope_smoke_run_writes_points_pareto_reads(tmp_path, capsys):
    pytest.importorskip("morl_baselines", reason="morl-baselines is not installed (pip install -e '.[morl]')")
    out = tmp_path / "envelope.json"
    assert main(["envelope", "paper", "--config", str(ROOT / "train" / "aligned.yaml"), "--steps", "300", "--seeds", "0",
                 "--weights-grid", "1", "-o", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["method"].startswith("Envelope") and data["runs"][0]["steps"] == 300
    points = data["runs"][0]["points"]
    assert [p["label"] for p in points] == ["0,0,1", "0,1,0", "1,0,0"]
    assert all(np.isfinite([p["time_s"], p["energy"], p["exposure_m"]]).all() for p in points)
    from pmrobot.experiments.fronts.pareto import load_peer

    peer = load_peer(out)
    assert peer["runs"][0]["points"][0]["kind"] == "peer"


def test_the_pymoo_trap_is_avoided_without_editing_the_package(monkeypatch):
    """morl-baselines' train() asks pymoo for Riesz-energy weights with seed=, which some pymoo
    releases refuse; during training our wrapper answers instead, and puts the original back."""
    pytest.importorskip("morl_baselines", reason="morl-baselines is not installed (pip install -e '.[morl]')")
    from morl_baselines.multi_policy.envelope import envelope

    from pmrobot.experiments.fronts.envelope import _no_energy_weights

    def broken(dim, n, seed=42):
        raise TypeError("energy method got random_state=None")

    monkeypatch.setattr(envelope, "equally_spaced_weights", broken)
    with _no_energy_weights(envelope):
        weights = envelope.equally_spaced_weights(3, 100)
        assert len(weights) == 100 and np.allclose([w.sum() for w in weights], 1.0)
    assert envelope.equally_spaced_weights is broken


def test_envelope_without_the_extra_is_one_line(tmp_path, capsys, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_morl(name, *args, **kwargs):
        if name.startswith("morl_baselines"):
            raise ImportError("No module named 'morl_baselines'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_morl)
    assert main(["envelope", "paper", "--steps", "10", "-o", str(tmp_path / "e.json")]) == 1
    err = capsys.readouterr().err
    assert "pip install -e '.[morl]'" in err and "Traceback" not in err
    assert main(["envelope", "paper", "-o", str(tmp_path / "e.json")]) == 1
    assert "--steps N or --steps-of" in capsys.readouterr().err


def test_a_bad_peer_file_is_one_line(tmp_path, capsys):
    bad = tmp_path / "peer.json"
    bad.write_text('{"method": "x"}')
    assert main(["pareto", str(tmp_path / "none"), "--peer", str(bad)]) == 1
    err = capsys.readouterr().err
    assert "not a peer points file" in err and "Traceback" not in err
