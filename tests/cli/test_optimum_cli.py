"""`pmrobot optimum` and `evaluate --optimum` from the user's seat: what they say when something is wrong."""

import json
import sys

import pytest

from pmrobot.cli import main


def test_without_casadi_the_command_says_how_to_get_it(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "casadi", None)  # import casadi now raises ImportError
    assert main(["optimum", "paper", "--objectives", "hasty"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "pip install 'pmrobot[optimum]'" in err


def test_an_unknown_objective_is_one_line(capsys):
    assert main(["optimum", "paper", "--objectives", "hasty,fast"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "'fast'" in err and "energy, hasty, safe" in err


def test_the_output_file_is_not_overwritten_unasked(tmp_path, capsys):
    out = tmp_path / "mine.json"
    out.write_text("{}")
    assert main(["optimum", "paper", "-o", str(out)]) == 1
    assert "--force" in capsys.readouterr().err and json.loads(out.read_text()) == {}


def test_the_plan_is_written_and_drawn(tmp_path, capsys):
    pytest.importorskip("casadi")
    world = tmp_path / "straight.yaml"
    world.write_text("name: straight\nbounds: [[0, 0], [8, 3]]\nstart: {position: [1, 1.5], heading_deg: 0}\ntarget: {position: [6, 1.5], radius: 0.3}\nregions: []\n")
    out, plot = tmp_path / "o.json", tmp_path / "o.png"
    assert main(["optimum", str(world), "--objectives", "hasty", "-o", str(out), "--plot", str(plot)]) == 0
    text = capsys.readouterr().out
    assert "reproduces every plan" in text and f"wrote {plot}" in text
    assert json.loads(out.read_text())["hasty"]["replay_agrees"] and plot.stat().st_size > 10_000
