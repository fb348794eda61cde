"""Figures: the world map and its fields, the dynamics cross-check, trajectories, torques and learning
curves. Drawn on `matplotlib.figure.Figure` objects, not pyplot: nothing here touches the global
backend or opens a window, so plotting works headless, in worker processes, and beside a user's own
interactive figures."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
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


def draw_world(ax, world: World) -> None:
    """Bounds, regions filled by kind and named, the start pose as an arrow, the target."""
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
    ax.text(sx, sy - 1.5 * world.robot.footprint_radius, "start", ha="center", va="top", fontsize=8, color="green")
    ax.add_patch(Circle(world.target_position, world.target_radius, facecolor="gold", edgecolor="darkgoldenrod"))
    tx, ty = world.target_position
    ax.text(tx, ty - 1.5 * world.target_radius, "target", ha="center", va="top", fontsize=8)
    margin = 0.02 * max(world.size)
    ax.set_xlim(x0 - margin, x1 + margin)
    ax.set_ylim(y0 - margin, y1 + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def plot_world(world: World, path: str | Path) -> None:
    fig, ax = subplots(figsize=(6, 6))
    draw_world(ax, world)
    ax.set_title(f"{world.name}" + (f": {world.description}" if world.description else ""), fontsize=9)
    save_figure(fig, path)


def plot_field(world: World, fields, name: str, path: str | Path, label: str | None = None) -> None:
    """The cost-to-go field `name` (pmrobot.fields) as filled contours, with the streamlines the robot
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


def _min_span(ax, values, span: float, axis: str = "y") -> None:
    """Widen an axis to at least `span`, so that round-off (1e-17) is not drawn as a curve."""
    lo, hi = float(min(values)), float(max(values))
    if hi - lo < span:
        mid = (hi + lo) / 2
        (ax.set_ylim if axis == "y" else ax.set_xlim)(mid - span / 2, mid + span / 2)


def plot_crosscheck(results, path: str | Path) -> None:
    """Paths and v, phi, phidot over time of pymunk (solid) and the reference (dashed), per scenario."""
    rows = len(results)
    fig, axes = subplots(rows, 4, figsize=(14, 2.2 * rows), squeeze=False)
    for row, result in zip(axes, results):
        sim, ref = result.simulated, result.reference
        t = [i * 1.0 for i in range(len(sim))]
        row[0].plot(sim[:, 0], sim[:, 1], "C0-", label="pymunk")
        row[0].plot(ref[:, 0], ref[:, 1], "C1--", label="reference")
        _min_span(row[0], sim[:, 0], 1.0, "x")
        _min_span(row[0], sim[:, 1], 1.0, "y")
        row[0].set_ylabel(result.name + ("" if result.passed else "  FAIL"), fontsize=8)
        for ax, col, name in zip(row[1:], (3, 2, 4), ("v [m/s]", "phi [rad]", "phidot [rad/s]")):
            ax.plot(t, sim[:, col], "C0-")
            ax.plot(t, ref[:, col], "C1--")
            _min_span(ax, [*sim[:, col], *ref[:, col]], 0.1)
            ax.set_title(name, fontsize=8)
            ax.tick_params(labelsize=7)
        row[0].tick_params(labelsize=7)
    axes[0][0].legend(fontsize=7)
    axes[-1][1].set_xlabel("control step")
    fig.tight_layout()
    save_figure(fig, path)


BEHAVIOUR_COLOURS = {"energy": "tab:green", "hasty": "tab:red", "safe": "tab:blue", "potential_field": "tab:gray", "potential_field_safe": "tab:cyan"}
BEHAVIOUR_TITLES = {
    "energy": "(a) energy minimum",
    "hasty": "(b) hasty",
    "safe": "(c) safe",
    "potential_field": "potential field alone",
    "potential_field_safe": "potential field alone, safe's field",
}


def plot_trajectories(world: World, episodes, path: str | Path) -> None:
    """Paper Fig. 4: each behaviour's greedy path on the world map."""
    fig, axes = subplots(1, len(episodes), figsize=(4.2 * len(episodes), 4.4), squeeze=False)
    for ax, ep in zip(axes[0], episodes):
        draw_world(ax, world)
        tr = ep.trajectory
        if "driving" in tr:  # a selector's episode: each step coloured by the behaviour driving it
            _path_by_driver(ax, tr)
        else:
            ax.plot(tr["x"], tr["y"], color=BEHAVIOUR_COLOURS.get(ep.behaviour, "tab:purple"), linewidth=2)
        ax.set_title(
            f"{BEHAVIOUR_TITLES.get(ep.behaviour, ep.behaviour)}\n{'reached' if ep.reached else 'NOT reached'} in {ep.time_s:.1f} s, "
            f"energy {ep.energy:.3f}, danger {ep.danger_time_s:.1f} s",
            fontsize=8,
        )
    fig.tight_layout()
    save_figure(fig, path)


def _path_by_driver(ax, tr) -> None:
    from matplotlib.collections import LineCollection

    points = np.column_stack([tr["x"], tr["y"]])
    segments = np.stack([points[:-1], points[1:]], axis=1)
    drivers = list(tr["driving"])
    colours = [BEHAVIOUR_COLOURS.get(d, "tab:purple") for d in drivers]
    ax.add_collection(LineCollection(segments, colors=colours, linewidths=2))
    from matplotlib.lines import Line2D

    seen = list(dict.fromkeys(drivers))
    ax.legend(handles=[Line2D([], [], color=BEHAVIOUR_COLOURS.get(d, "tab:purple"), linewidth=2, label=d) for d in seen], fontsize=7, loc="lower right")


def plot_torques(episodes, path: str | Path) -> None:
    """Paper Fig. 5: right and left wheel torques over time, total (u_c + u_q) and the controller's share."""
    fig, axes = subplots(len(episodes), 1, figsize=(8, 2.2 * len(episodes)), sharex=True, squeeze=False)
    for ax, ep in zip(axes[:, 0], episodes):
        tr = ep.trajectory
        t = tr["t"][1:]
        ax.plot(t, tr["u_r"], color="tab:red", label="u_r")
        ax.plot(t, tr["u_l"], color="tab:blue", label="u_l")
        ax.plot(t, tr["u_cr"], color="tab:red", linestyle=":", linewidth=1, label="u_cr (controller)")
        ax.plot(t, tr["u_cl"], color="tab:blue", linestyle=":", linewidth=1, label="u_cl (controller)")
        ax.set_ylabel("torque")
        ax.set_title(f"{BEHAVIOUR_TITLES.get(ep.behaviour, ep.behaviour)}: energy {ep.energy:.3f}", fontsize=9)
    axes[0, 0].legend(fontsize=7, ncol=4, loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    save_figure(fig, path)


def plot_learning_curves(evals: list[dict], trials: list[dict], controller_returns: dict, path: str | Path) -> None:
    """Per objective: the greedy behaviour's own return at each evaluation, the training trials' returns
    of that objective (all behaviours, smoothed), and the potential field's return for reference."""
    import numpy as np

    from pmrobot.env.rewards import OBJECTIVES

    fig, axes = subplots(1, len(OBJECTIVES), figsize=(5 * len(OBJECTIVES), 3.6))
    for ax, objective in zip(axes, OBJECTIVES):
        key = f"return_{objective}"
        x = np.array([int(r["trial"]) for r in trials])
        y = np.array([float(r[key]) for r in trials])
        if len(y):
            window = max(1, min(30, len(y) // 5))
            smooth = np.convolve(y, np.ones(window) / window, mode="valid")
            ax.plot(x, y, ".", color="lightgray", markersize=2, label="training trials")
            ax.plot(x[window - 1 :], smooth, color="gray", linewidth=1, label=f"training, mean of {window}")
        own = [r for r in evals if r["behaviour"] == objective]
        ax.plot([int(r["trial"]) for r in own], [float(r[key]) for r in own], "o-", color=BEHAVIOUR_COLOURS[objective], markersize=3, label=f"greedy {objective} behaviour")
        ax.axhline(controller_returns[objective], color="black", linestyle="--", linewidth=1, label="potential field alone")
        ax.set_title(f"{objective} objective", fontsize=10)
        ax.set_xlabel("trial")
        ax.set_ylabel("return")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)


def plot_group_curves(curves: dict, path: str | Path, band: str = "mean ± std over seeds") -> None:
    """Each group's greedy own-objective return across runs: {group: {objective: (trials, centre, low, high)}}."""
    from pmrobot.env.rewards import OBJECTIVES

    fig, axes = subplots(1, len(OBJECTIVES), figsize=(5 * len(OBJECTIVES), 3.6))
    for ax, objective in zip(axes, OBJECTIVES):
        for i, (group, by_objective) in enumerate(curves.items()):
            t, centre, low, high = by_objective[objective]
            ax.plot(t, centre, color=f"C{i}", label=group)
            ax.fill_between(t, low, high, color=f"C{i}", alpha=0.2)
        ax.set_title(f"{objective}: greedy return ({band})", fontsize=9)
        ax.set_xlabel("trial")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)


def plot_thresholds(rows: list[tuple[str, str, list]], path: str | Path) -> None:
    """Trials to threshold per seed (dots; never-reached drawn at the right edge), per objective and arm."""
    from pmrobot.env.rewards import OBJECTIVES

    arms = list(dict.fromkeys(arm for arm, _, _ in rows))
    fig, axes = subplots(1, len(OBJECTIVES), figsize=(5 * len(OBJECTIVES), 0.5 * len(arms) + 1.4), sharey=True)
    edge = max([v for _, _, vs in rows for v in vs if v is not None] + [1]) * 1.1
    for ax, objective in zip(axes, OBJECTIVES):
        for i, arm in enumerate(arms):
            values = next(vs for a, o, vs in rows if a == arm and o == objective)
            rows_y = [i + 0.5 * (k - (len(values) - 1) / 2) / max(len(values), 1) for k in range(len(values))]  # one row per seed
            ax.plot([v for v in values if v is not None], [y for v, y in zip(values, rows_y) if v is not None], "o", color=f"C{i}", alpha=0.7)
            ax.plot([edge for v in values if v is None], [y for v, y in zip(values, rows_y) if v is None], "x", color="black")
        ax.set_xlim(-0.03 * edge, edge * 1.05)
        ax.set_yticks(range(len(arms)), arms, fontsize=7)
        ax.set_title(f"{objective}: trials to threshold, one dot per seed (x: never)", fontsize=9)
        ax.set_xlabel("trial")
    fig.tight_layout()
    save_figure(fig, path)
