"""Seeing the robot move: render modes (Gymnasium's checker, RecordVideo) and `pmrobot animate`."""

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pmrobot  # noqa: F401  (registers pmrobot/World-v0)
from pmrobot.env.render import NO_DISPLAY
from pmrobot.env.world_env import WorldEnv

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


