"""Frames of a moving robot: the world drawn once, then per frame the robot's footprint and heading,
its trail, the terrain under its wheels, the behaviour driving, the time and the energy so far.

`FrameRenderer` draws on matplotlib's Agg canvas with blitting: the static world is rendered once
into a cached background, and a frame restores it and draws only the moving artists, so a frame
costs the same on a map of 3 regions as on one of 30. `WorldEnv(render_mode="rgb_array")` returns its
frames; `render_mode="human"` shows them in a window (`HumanWindow`); `pmrobot animate` composes them.
"""

from __future__ import annotations

import math
import os
import sys
import warnings
from dataclasses import dataclass

import numpy as np
from matplotlib import rc_context
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

from pmrobot.env.drawing import BEHAVIOUR_COLOURS, draw_world
from pmrobot.world.worldfile import World

DEFAULT_WIDTH_PX = 480


@dataclass(frozen=True)
class RobotState:
    """What one frame shows."""

    position: tuple[float, float]
    heading: float  # rad
    trail: tuple[np.ndarray, np.ndarray]  # x, y of the path so far
    terrain: tuple[str | None, str | None] = (None, None)  # region under the right and left wheel
    behaviour: str | None = None  # the behaviour driving, if known
    time_s: float = 0.0
    energy: float = 0.0  # torque-seconds so far


class RobotOverlay:
    """The moving artists of one robot on an axes that shows its world: trail, footprint, heading and
    a status line above the map. They are `animated`: a full draw leaves them out (so the cached
    background holds the world alone), and `draw` paints them over it."""

    def __init__(self, ax, world: World):
        self.ax = ax
        self._radius = world.robot.footprint_radius
        self._trail = Line2D([], [], color="black", linewidth=1.5, animated=True)
        self._body = Circle((0, 0), self._radius, facecolor="white", edgecolor="black", linewidth=1.5, animated=True)
        self._heading = Line2D([], [], color="black", linewidth=2, animated=True)
        self._status = ax.text(0.0, 1.01, "", transform=ax.transAxes, ha="left", va="bottom", fontsize=8, animated=True)
        ax.add_line(self._trail)
        ax.add_patch(self._body)
        ax.add_line(self._heading)

    def draw(self, state: RobotState) -> None:
        colour = BEHAVIOUR_COLOURS.get(state.behaviour or "", "black")
        x, y = state.position
        self._trail.set_data(*state.trail)
        self._body.center = (x, y)
        r = 1.6 * self._radius
        self._heading.set_data([x, x + r * math.cos(state.heading)], [y, y + r * math.sin(state.heading)])
        for artist in (self._trail, self._heading, self._status):
            artist.set_color(colour)
        self._body.set_edgecolor(colour)
        right, left = (t or "plain" for t in state.terrain)
        wheels = right if right == left else f"{right} | {left}"
        driving = f"{state.behaviour}   " if state.behaviour else ""
        self._status.set_text(f"{driving}t {state.time_s:.1f} s   energy {state.energy:.3f}   on {wheels}")
        with rc_context({"text.hinting": "no_hinting"}):  # half the cost of a hinted line, the bulk of a frame
            for artist in (self._trail, self._body, self._heading, self._status):
                self.ax.draw_artist(artist)


def world_axes(ax, world: World, title: str | None = None) -> None:
    """A world's map, compact, with room above it for a status line."""
    draw_world(ax, world)
    ax.set_xlabel("")
    ax.set_ylabel("")
    ax.tick_params(labelsize=7)
    ax.set_title(title or " ", fontsize=9, loc="left", pad=16)


class FrameRenderer:
    """Renders `RobotState`s of one world to RGB arrays of shape (height, width, 3), uint8."""

    def __init__(self, world: World, width_px: int = DEFAULT_WIDTH_PX, title: str | None = None):
        w, h = world.size
        dpi = 100
        width_in = width_px / dpi
        self.figure = fig = Figure(figsize=(width_in, width_in * h / w + 0.45), dpi=dpi)
        self.canvas = FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        world_axes(ax, world, title)
        fig.tight_layout(pad=0.4)
        self._robot = RobotOverlay(ax, world)
        self.canvas.draw()  # the static world, once
        self._background = self.canvas.copy_from_bbox(fig.bbox)

    def redraw(self) -> None:
        """Draw the whole figure anew, the world included: what each frame would cost without the
        cached background (the baseline of `pmrobot bench`)."""
        self.canvas.draw()

    def frame(self, state: RobotState) -> np.ndarray:
        self.canvas.restore_region(self._background)
        self._robot.draw(state)
        return canvas_rgb(self.canvas)


def canvas_rgb(canvas: FigureCanvasAgg) -> np.ndarray:
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def display_available() -> bool:
    """Whether a window can open: always on macOS and Windows; on Linux and the BSDs only with an X11
    or Wayland display."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


NO_DISPLAY = (
    "render_mode='human' needs a display, and this session has none (neither DISPLAY nor WAYLAND_DISPLAY is set); "
    "no window will open. Use render_mode='rgb_array' for frames, or `pmrobot animate` for a GIF or MP4."
)


class HumanWindow:
    """A matplotlib window showing frames at a frame rate (render_mode='human'). Where no window can
    open (no display, or matplotlib has no interactive backend), it warns once and shows nothing."""

    def __init__(self, fps: float):
        self.fps = fps
        self._image = None
        self._figure = None
        self.available = display_available()
        if not self.available:
            warnings.warn(NO_DISPLAY, stacklevel=3)

    def show(self, frame: np.ndarray) -> None:
        if not self.available:
            return
        import matplotlib.pyplot as plt

        if self._figure is None:
            from matplotlib.backends import BackendFilter, backend_registry

            if plt.get_backend().lower() not in backend_registry.list_builtin(BackendFilter.INTERACTIVE):
                self.available = False
                warnings.warn(
                    f"render_mode='human': matplotlib's backend is {plt.get_backend()!r}, which cannot open a window "
                    "(install a GUI toolkit such as tkinter or PyQt, or set MPLBACKEND); no window will open.",
                    stacklevel=3,
                )
                return
            height, width, _ = frame.shape
            self._figure = plt.figure("pmrobot", figsize=(width / 100, height / 100), dpi=100)
            ax = self._figure.add_axes((0, 0, 1, 1))
            ax.set_axis_off()
            self._image = ax.imshow(frame)
            plt.show(block=False)
        else:
            self._image.set_data(frame)
        plt.pause(1.0 / self.fps)

    def close(self) -> None:
        if self._figure is not None:
            import matplotlib.pyplot as plt

            plt.close(self._figure)
            self._figure = None
