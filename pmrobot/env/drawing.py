"""Drawing a world on matplotlib `Figure` objects (never pyplot: nothing touches the global backend
or opens a window, so drawing works headless, in worker processes, and beside a user's own
figures): regions by kind, the start pose and the target (`draw_world`), a world or one of its
cost-to-go fields to a PNG (`plot_world`, `plot_field`), and the colours of who drives."""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from pmrobot.files.atomic import atomic_write
from pmrobot.world.worldfile import World

KIND_STYLE = {
    "obstacle": {"facecolor": "#555555", "edgecolor": "#222222"},
    "slippery": {"facecolor": "#9ecae1", "edgecolor": "#3182bd"},
    "danger": {"facecolor": "#fc9272", "edgecolor": "#de2d26"},
}


def save_figure(fig, path: str | Path) -> None:
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=120, bbox_inches="tight", format="png"))


def subplots(nrows: int = 1, ncols: int = 1, figsize=None, **kwargs):
    """`pyplot.subplots` without pyplot: a bare Figure (rendered by Agg when saved)."""
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(nrows, ncols, **kwargs)


def draw_world(ax, world: World, labels: bool = True) -> None:
    """Bounds, regions filled by kind and named, the start pose as an arrow, the target (`labels`
    false: no names and no tasks section, for small panels)."""
    (x0, y0), (x1, y1) = world.bounds
    ax.add_patch(Polygon([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], closed=True, fill=False, linewidth=2, edgecolor="black"))
    for region in world.regions:
        style = KIND_STYLE[region.kind]
        if region.circle is not None:
            center, radius = region.circle
            patch = Circle(center, radius, alpha=0.8, **style)
            label_at = center
        else:
            patch = Polygon(region.polygon, closed=True, alpha=0.8, **style)
            label_at = (
                sum(p[0] for p in region.polygon) / len(region.polygon),
                sum(p[1] for p in region.polygon) / len(region.polygon),
            )
        ax.add_patch(patch)
        if not labels:
            continue
        label = region.name if region.kind == "obstacle" else f"{region.name}\n×{region.torque_scale:g}"
        ax.text(
            *label_at,
            label,
            ha="center",
            va="center",
            fontsize=8,
            bbox={"boxstyle": "round", "facecolor": "white", "alpha": 0.7, "linewidth": 0},
        )
    sx, sy = world.start_position
    heading = math.radians(world.start_heading_deg)
    size = 0.06 * max(world.size)
    ax.add_patch(Circle((sx, sy), world.robot.footprint_radius, fill=False, edgecolor="green"))
    ax.annotate(
        "",
        xy=(sx + size * math.cos(heading), sy + size * math.sin(heading)),
        xytext=(sx, sy),
        arrowprops={"arrowstyle": "->", "color": "green", "linewidth": 2},
    )
    if labels:
        ax.text(sx, sy - 1.5 * world.robot.footprint_radius, "start", ha="center", va="top", fontsize=8, color="green")
    ax.add_patch(Circle(world.target_position, world.target_radius, facecolor="gold", edgecolor="darkgoldenrod"))
    tx, ty = world.target_position
    if labels:
        ax.text(tx, ty - 1.5 * world.target_radius, "target", ha="center", va="top", fontsize=8)
    if world.tasks is not None and labels:
        draw_tasks(ax, world)
    margin = 0.02 * max(world.size)
    ax.set_xlim(x0 - margin, x1 + margin)
    ax.set_ylim(y0 - margin, y1 + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


TRAINING_COLOUR, HELD_OUT_COLOUR = "dimgray", "tab:purple"
"""a tasks section's training start areas and targets, and its held-out ones"""


def draw_tasks(ax, world: World) -> None:
    """A tasks section: start areas dashed, targets as crosses; the training part green, the held-out purple."""
    for area in world.tasks.starts:
        colour = HELD_OUT_COLOUR if area.held_out else TRAINING_COLOUR
        shape = area.shape
        style = {"fill": False, "linestyle": "--", "linewidth": 1.2, "edgecolor": colour}
        ax.add_patch(Circle(*shape.circle, **style) if shape.circle is not None else Polygon(shape.polygon, closed=True, **style))
    for held_out in (False, True):
        points = [t.position for t in world.tasks.targets if t.held_out == held_out]
        if points:
            xs, ys = zip(*points)
            ax.scatter(xs, ys, marker="x", s=30, color=HELD_OUT_COLOUR if held_out else TRAINING_COLOUR, zorder=5,
                       label="held-out targets and starts" if held_out else "training targets and starts")
    ax.legend(fontsize=7, loc="lower right")


def plot_world(world: World, path: str | Path) -> None:
    fig, ax = subplots(figsize=(6, 6))
    draw_world(ax, world)
    ax.set_title(f"{world.name}" + (f": {world.description}" if world.description else ""), fontsize=9)
    save_figure(fig, path)


def plot_field(world: World, fields, name: str, path: str | Path, label: str | None = None) -> None:
    """The cost-to-go field `name` (pmrobot.env.fields) as filled contours, with the streamlines the robot
    would follow down its gradient; nodes the inflated footprint cannot reach are hatched out."""
    import numpy as np

    xs, ys = fields.grid()
    values = fields.values[name]
    gy, gx = np.gradient(values, fields.hy, fields.hx)
    norm = np.hypot(gx, gy)
    norm[norm == 0] = 1.0
    fig, ax = subplots(figsize=(7, 7 * world.size[1] / max(world.size[0], 1e-9) + 0.6))
    filled = ax.contourf(xs, ys, values, levels=30, cmap="viridis")
    fig.colorbar(filled, ax=ax, shrink=0.8, label=f"{name} cost-to-go [m of plain driving]")
    ax.contour(xs, ys, values, levels=15, colors="white", linewidths=0.4, alpha=0.6)
    ax.contourf(xs, ys, (~fields.free).astype(float), levels=[0.5, 1.5], colors="none", hatches=["////"])
    draw_world(ax, world)
    for patch in ax.patches:
        patch.set_alpha(0.35)
    ax.streamplot(xs, ys, -gx / norm, -gy / norm, color="white", linewidth=0.7, density=1.2, arrowsize=0.8)
    title = name if label in (None, name) else f"{label} ({name})"
    ax.set_title(f"{world.name}: {title} field (resolution {fields.hx:.3g} m, footprint + {fields.margin_m:g} m)", fontsize=9)
    save_figure(fig, path)


BEHAVIOUR_COLOURS = {"energy": "tab:green", "hasty": "tab:red", "safe": "tab:blue", "potential_field": "tab:gray", "potential_field_safe": "tab:cyan"}


BEHAVIOUR_TITLES = {
    "energy": "(a) energy minimum",
    "hasty": "(b) hasty",
    "safe": "(c) safe",
    "potential_field": "potential field alone",
    "potential_field_safe": "potential field alone, safe's field",
}
