"""`pmrobot animate`: the learned behaviours of a run drive from start to target, side by side, with
their wheel torques traced below, building up over time; written as a GIF (Pillow) or an MP4 (ffmpeg).

One frame per control step, played at `fps` (default 1/dt: simulated time). Each panel holds its
last frame once its episode has ended. The static parts (maps, torque axes) are drawn once; a frame
restores them and paints the moving artists (`render.RobotOverlay`, the torque lines).
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from pmrobot.env.drawing import BEHAVIOUR_COLOURS, BEHAVIOUR_TITLES
from pmrobot.env.render import RobotOverlay, RobotState, canvas_rgb, world_axes
from pmrobot.env.rewards import OBJECTIVES
from pmrobot.files.atomic import atomic_write
from pmrobot.learn.build import load_learner
from pmrobot.learn.rollouts import Episode, run_episode

FORMATS = (".gif", ".mp4")


class AnimationError(Exception):
    """An animation cannot be written as asked (its message says why)."""


def ffmpeg_executable() -> str | None:
    """ffmpeg on PATH, else the binary of the imageio-ffmpeg package (the `video` extra), else None."""
    found = shutil.which("ffmpeg")
    if found:
        return found
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    try:
        return imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError:
        return None


def check_output(path: str | Path) -> str:
    """The output's format ('.gif' or '.mp4'), or AnimationError saying what is missing."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise AnimationError(f"{path}: the output must end in .gif or .mp4, not {suffix or 'nothing'!r}")
    if suffix == ".mp4" and ffmpeg_executable() is None:
        raise AnimationError(
            f"{path}: writing MP4 needs ffmpeg, which is neither on PATH nor installed with the video extra "
            "(pip install -e '.[video]'); write a .gif instead"
        )
    return suffix


def rollouts(run_dir: str | Path, behaviours: list[str], selector=None) -> tuple[object, list[Episode]]:
    """The world and one recorded greedy rollout of each behaviour ('potential_field': the controller
    alone), then of `selector` if given (a rules file or weights: `pmrobot.learn.selection.selector_from`)."""
    cfg, env, learner = load_learner(Path(run_dir))
    episodes = []
    if selector is not None:
        from pmrobot.learn.policy import Policy
        from pmrobot.learn.rollouts import run_policy
        from pmrobot.learn.selection import selector_from

        chosen = selector_from(selector)
        episodes.append(run_policy(env, Policy(learner, chosen, cfg, env.world), record=True))
    for name in behaviours:
        if name == "potential_field":
            episodes.append(run_episode(env, None, None, "controller", record=True))
        else:
            episodes.append(run_episode(env, learner, OBJECTIVES.index(name), "greedy", record=True))
    return env.world, episodes


class Animator:
    """Frames of several recorded episodes of one world, side by side, torques below."""

    def __init__(self, world, episodes: list[Episode], panel_px: int = 320):
        self.episodes = episodes
        n = len(episodes)
        w, h = world.size
        dpi = 100
        panel_in = panel_px / dpi
        map_h = panel_in * h / w + 0.4
        self.figure = fig = Figure(figsize=(panel_in * n, map_h + 1.5), dpi=dpi)
        self.canvas = FigureCanvasAgg(fig)
        grid = fig.add_gridspec(2, n, height_ratios=(map_h, 1.5))
        t_end = max(float(ep.trajectory["t"][-1]) for ep in episodes)
        u_all = np.concatenate([np.concatenate([ep.trajectory["u_r"], ep.trajectory["u_l"]]) for ep in episodes if len(ep.trajectory["u_r"])] or [np.zeros(1)])
        u_lo, u_hi = float(u_all.min()), float(u_all.max())
        pad = 0.1 * max(u_hi - u_lo, 1e-3)
        self._robots, self._torques = [], []
        for i, ep in enumerate(episodes):
            ax = fig.add_subplot(grid[0, i])
            title = f"{BEHAVIOUR_TITLES.get(ep.behaviour, ep.behaviour)}: {'reached' if ep.reached else 'NOT reached'} in {ep.time_s:.1f} s"
            world_axes(ax, world, title)
            self._robots.append(RobotOverlay(ax, world))
            tax = fig.add_subplot(grid[1, i])
            tax.set_xlim(0, max(t_end, 1e-3))
            tax.set_ylim(u_lo - pad, u_hi + pad)
            tax.tick_params(labelsize=7)
            tax.set_xlabel("time [s]", fontsize=8)
            if i == 0:
                tax.set_ylabel("torque [N m]", fontsize=8)
            colour = BEHAVIOUR_COLOURS.get(ep.behaviour, "black")
            right = Line2D([], [], color=colour, linewidth=1.2, animated=True, label="right")
            left = Line2D([], [], color=colour, linewidth=1.2, linestyle="--", animated=True, label="left")
            tax.add_line(right)
            tax.add_line(left)
            tax.legend(handles=[right, left], fontsize=6, loc="upper right")
            self._torques.append((tax, right, left))
        fig.tight_layout(pad=0.4)
        self.canvas.draw()
        self._background = self.canvas.copy_from_bbox(fig.bbox)
        self.frames = max(len(ep.trajectory["t"]) for ep in episodes)

    def frame(self, k: int) -> np.ndarray:
        """Frame k: every episode at its state k (or its last)."""
        self.canvas.restore_region(self._background)
        for ep, robot, (tax, right, left) in zip(self.episodes, self._robots, self._torques):
            tr = ep.trajectory
            j = min(k, len(tr["t"]) - 1)
            driving = ep.behaviour if "driving" not in tr else str(tr["driving"][min(j, len(tr["driving"]) - 1)])
            robot.draw(
                RobotState(
                    (float(tr["x"][j]), float(tr["y"][j])), float(tr["heading"][j]), (tr["x"][: j + 1], tr["y"][: j + 1]),
                    (tr["terrain_r"][j], tr["terrain_l"][j]), driving, float(tr["t"][j]), float(tr["energy"][j]),
                )
            )
            right.set_data(tr["t"][1 : j + 1], tr["u_r"][:j])
            left.set_data(tr["t"][1 : j + 1], tr["u_l"][:j])
            tax.draw_artist(right)
            tax.draw_artist(left)
        return canvas_rgb(self.canvas)


def write_gif(frames, path: Path, fps: float) -> None:
    from PIL import Image

    images = (Image.fromarray(f).quantize(colors=128, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE) for f in frames)
    first = next(images)
    atomic_write(path, lambda tmp: first.save(tmp, format="GIF", save_all=True, append_images=images, duration=round(1000 / fps), loop=0))


def write_mp4(frames, path: Path, fps: float, shape: tuple[int, int]) -> None:
    height, width = shape

    def write(tmp: Path) -> None:
        command = [
            ffmpeg_executable(), "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{width}x{height}",
            "-r", f"{fps:g}", "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", "-f", "mp4", str(tmp),
        ]
        with subprocess.Popen(command, stdin=subprocess.PIPE, stderr=subprocess.PIPE) as proc:
            try:
                for frame in frames:
                    proc.stdin.write(frame.tobytes())
                proc.stdin.close()
            except BrokenPipeError:
                pass
            error = proc.stderr.read().decode(errors="replace").strip()
            if proc.wait() != 0:
                raise AnimationError(f"{path}: ffmpeg failed: {error or 'exit status ' + str(proc.returncode)}")

    atomic_write(path, write)


def animate(
    run_dir: str | Path, out: str | Path, behaviours: list[str] | None = None, fps: float | None = None, progress=None, selector=None
) -> dict:
    """Write the animation; returns {"frames", "fps", "path", "behaviours"}. Default: the three
    behaviours; with a `selector` and no `behaviours`, its episode alone. `progress(done, total)` is
    called after each frame."""
    out = Path(out)
    suffix = check_output(out)
    behaviours = behaviours or ([] if selector is not None else list(OBJECTIVES))
    world, episodes = rollouts(run_dir, behaviours, selector)
    behaviours = [ep.behaviour for ep in episodes]
    animator = Animator(world, episodes)
    dt = float(episodes[0].trajectory["t"][1] - episodes[0].trajectory["t"][0]) if len(episodes[0].trajectory["t"]) > 1 else 0.1
    fps = fps or 1.0 / dt
    total = animator.frames

    def frames():
        for k in range(total):
            frame = animator.frame(k)
            if progress is not None:
                progress(k + 1, total)
            yield frame

    if suffix == ".gif":
        write_gif(frames(), out, fps)
    else:
        height, width = animator.canvas.get_width_height()[::-1]
        write_mp4(frames(), out, fps, (height, width))
    return {"path": str(out), "frames": total, "fps": fps, "behaviours": behaviours}
