"""Seeing the robot move: render modes (Gymnasium's checker, RecordVideo) and `pmrobot animate`."""

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pmrobot  # noqa: F401  (registers pmrobot/World-v0)
from pmrobot.cli import main
from pmrobot.env.render import NO_DISPLAY
from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import TrainConfig
from pmrobot.learn.training import train

pytestmark = pytest.mark.filterwarnings("ignore:.*reward returned by `step\\(\\)` must be a float")


def test_check_env_with_its_render_check():
    """Through gymnasium.make, so that the checker also makes and renders every declared mode (human
    warns here, where there is no display, and shows nothing)."""
    env = gymnasium.make("pmrobot/World-v0", render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*needs a display")
        check_env(env.unwrapped)  # has the spec, so every render mode is made and checked
    assert env.metadata["render_fps"] == pytest.approx(1 / env.unwrapped.config.dt)
    assert set(env.metadata["render_modes"]) == {"rgb_array", "human"}


def test_rgb_array_frames_show_the_robot_moving():
    env = WorldEnv("paper", render_mode="rgb_array", dt=0.05)
    assert env.metadata["render_fps"] == pytest.approx(20.0)
    env.reset(seed=0)
    env.driving = "hasty"
    first = env.render()
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3
    for _ in range(30):
        env.step(np.zeros(2, dtype=np.float32))
    later = env.render()
    assert later.shape == first.shape
    changed = np.any(first != later, axis=2).mean()
    assert 0.0005 < changed < 0.2  # the robot, its trail and the status line moved; the world did not
    env.reset()
    assert np.any(env.render() != later)  # the trail starts again


def test_render_without_a_mode_or_before_reset():
    env = WorldEnv("paper")
    with pytest.warns(UserWarning, match="without a render_mode"):
        assert env.render() is None
    with pytest.raises(ValueError, match="render_mode must be one of"):
        WorldEnv("paper", render_mode="video")
    with pytest.raises(RuntimeError, match="reset"):
        WorldEnv("paper", render_mode="rgb_array").render()


def test_human_mode_says_when_there_is_no_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr("sys.platform", "linux")
    env = WorldEnv("paper", render_mode="human")
    with pytest.warns(UserWarning, match="needs a display"):
        env.reset(seed=0)
    assert "rgb_array" in NO_DISPLAY
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # said once, not every step
        env.step(np.zeros(2, dtype=np.float32))
        assert env.render() is None
    env.close()


def test_a_rendering_environment_pickles():
    import pickle

    env = WorldEnv("paper", render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    copy = pickle.loads(pickle.dumps(env))
    assert np.array_equal(copy.render(), frame)


def test_record_video_writes_a_playable_file(tmp_path):
    pytest.importorskip("moviepy", reason="RecordVideo needs moviepy (pip install -e '.[video]')")
    import imageio_ffmpeg

    env = gymnasium.wrappers.RecordVideo(
        gymnasium.make("pmrobot/World-v0", render_mode="rgb_array"), str(tmp_path), episode_trigger=lambda e: True,
        name_prefix="paper", disable_logger=True,
    )
    env.reset(seed=0)
    for _ in range(25):
        env.step(np.zeros(2, dtype=np.float32))
    env.close()
    (video,) = tmp_path.glob("paper-episode-0.mp4")
    reader = imageio_ffmpeg.read_frames(str(video))
    meta = next(reader)
    frames = sum(1 for _ in reader)
    assert frames == 26 and meta["fps"] == pytest.approx(10.0)


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("anim") / "run"
    train("paper", TrainConfig(trials=3, eval_every=0, env=TrainConfig().env), run)
    return run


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
    from pmrobot.experiments.animation import rollouts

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
    monkeypatch.setattr("pmrobot.experiments.animation.ffmpeg_executable", lambda: None)
    assert main(["animate", str(tiny_run), "-o", str(tmp_path / "x.mp4")]) == 1
    err = capsys.readouterr().err
    assert "needs ffmpeg" in err and "Traceback" not in err
    assert not (tmp_path / "x.mp4").exists()


def test_animate_writes_an_mp4_where_ffmpeg_exists(tiny_run, tmp_path):
    from pmrobot.experiments.animation import ffmpeg_executable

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
