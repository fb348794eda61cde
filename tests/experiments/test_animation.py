"""pmrobot animate: GIFs and MP4s of the learned behaviours and of a rule selector."""

import numpy as np
import pytest

import pmrobot  # noqa: F401  (registers pmrobot/World-v0)
from pmrobot.cli import main
from pmrobot.learn.config import TrainConfig
from pmrobot.learn.training import train


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("anim") / "run"
    train("paper", TrainConfig(trials=3, eval_every=0, env=TrainConfig().env), run)
    return run


@pytest.mark.expensive
def test_animate_writes_a_gif_of_the_three_behaviours(tiny_run, tmp_path, capsys):
    from PIL import Image

    out = tmp_path / "paper.gif"
    assert main(["animate", str(tiny_run), "-o", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    with Image.open(out) as gif:
        count = gif.n_frames
        gif.seek(0)
        first = np.asarray(gif.convert("RGB"))
        gif.seek(count - 1)
        last = np.asarray(gif.convert("RGB"))
        duration = gif.info["duration"]
    from pmrobot.experiments.media.animation import rollouts

    _, episodes = rollouts(tiny_run, ["energy", "hasty", "safe"])
    assert count == max(ep.steps for ep in episodes) + 1  # one frame per state, the longest episode's
    assert f"{count} frames" in printed and "energy, hasty, safe" in printed
    assert np.any(first != last) and duration == 100
    assert first.shape[1] > 2.5 * first.shape[0] * 0.5  # three panels side by side
    assert main(["animate", str(tiny_run), "-o", str(out), "--quiet"]) == 1  # exists: refused without --force
    assert "--force" in capsys.readouterr().err


def test_animate_one_behaviour_and_bad_outputs(tiny_run, tmp_path, capsys, monkeypatch):
    out = tmp_path / "hasty.gif"
    assert main(["animate", str(tiny_run), "--behaviour", "hasty", "-o", str(out), "--fps", "20", "--quiet"]) == 0
    assert "(hasty)" in capsys.readouterr().out
    assert main(["animate", str(tiny_run), "-o", str(tmp_path / "x.avi")]) == 1
    assert ".gif or .mp4" in capsys.readouterr().err
    monkeypatch.setattr("pmrobot.experiments.media.animation.ffmpeg_executable", lambda: None)
    assert main(["animate", str(tiny_run), "-o", str(tmp_path / "x.mp4")]) == 1
    err = capsys.readouterr().err
    assert "needs ffmpeg" in err and "Traceback" not in err
    assert not (tmp_path / "x.mp4").exists()


def test_animate_writes_an_mp4_where_ffmpeg_exists(tiny_run, tmp_path):
    from pmrobot.experiments.media.animation import ffmpeg_executable

    if ffmpeg_executable() is None:
        pytest.skip("no ffmpeg on PATH and no imageio-ffmpeg (pip install -e '.[video]')")
    import imageio_ffmpeg

    out = tmp_path / "paper.mp4"
    assert main(["animate", str(tiny_run), "--behaviour", "safe", "-o", str(out), "--quiet"]) == 0
    reader = imageio_ffmpeg.read_frames(str(out))
    next(reader)
    assert sum(1 for _ in reader) > 10


def test_animate_a_rule_selector(tiny_run, tmp_path, capsys):
    rules = tmp_path / "near.yaml"
    rules.write_text("min_dwell_s: 0\nrules:\n  - {when: 'target_distance < 6', use: safe}\n  - {use: hasty}\n")
    out = tmp_path / "rule.gif"
    assert main(["animate", str(tiny_run), "--selector", str(rules), "-o", str(out), "--quiet"]) == 0
    assert "(near)" in capsys.readouterr().out
    assert out.stat().st_size > 0
