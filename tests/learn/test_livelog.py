"""Live training curves: `pmrobot train --tensorboard DIR` writes an event file TensorBoard reads."""

import math

import pytest

from pmrobot.cli import main


def test_tensorboard_event_file_is_written_and_readable(tmp_path, capsys):
    pytest.importorskip("tensorboard", reason="tensorboard is not installed (pip install -e '.[tensorboard]')")
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    run, logs = tmp_path / "run", tmp_path / "tb"
    assert main(["train", "paper", "--trials", "4", "--out", str(run), "--tensorboard", str(logs), "--quiet"]) == 0
    events = EventAccumulator(str(logs / "run"))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    for objective in ("energy", "hasty", "safe"):
        assert f"td_error/{objective}" in tags
        assert f"greedy/{objective}/return_{objective}" in tags
    td = events.Scalars("td_error/hasty")
    assert [e.step for e in td] == [1, 2, 3, 4] and all(math.isfinite(e.value) and e.value > 0 for e in td)
    # the per-trial returns are the CSV's (the record), trial by trial
    import csv

    rows = list(csv.DictReader(open(run / "metrics.csv")))
    first = rows[0]
    name = first["behaviour"] + ("_random" if first["random"] == "1" else "")
    logged = events.Scalars(f"trial/{name}/return_safe")[0]
    assert logged.step == 1 and logged.value == pytest.approx(float(first["return_safe"]), rel=1e-6)  # float32 in the event file
    greedy = events.Scalars("greedy/energy/time_s")
    assert [e.step for e in greedy] == [0, 4]


def test_tensorboard_missing_is_one_line(tmp_path, capsys, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_tensorboard(name, *args, **kwargs):
        if name.startswith("torch.utils.tensorboard") or name.startswith("tensorboard"):
            raise ImportError("No module named 'tensorboard'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_tensorboard)
    assert main(["train", "paper", "--trials", "1", "--out", str(tmp_path / "run"), "--tensorboard", str(tmp_path / "tb")]) == 1
    err = capsys.readouterr().err
    assert "pip install -e '.[tensorboard]'" in err and "Traceback" not in err
    assert not (tmp_path / "run").exists()  # refused before the run folder was made
