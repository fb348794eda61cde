"""Figures of experiments: the dynamics cross-check, trajectories, torques and learning curves, and
the curves and thresholds of sweeps (world maps and fields: `pmrobot.env.drawing`). Drawn on
`matplotlib.figure.Figure` objects, not pyplot, like every figure of pmrobot."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pmrobot.env.drawing import BEHAVIOUR_COLOURS, BEHAVIOUR_TITLES, draw_world, save_figure, subplots
from pmrobot.world.worldfile import World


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
            if objective not in by_objective:  # a stock learner of another objective
                continue
            t, centre, low, high = by_objective[objective]
            ax.plot(t, centre, color=f"C{i}", label=group)
            ax.fill_between(t, low, high, color=f"C{i}", alpha=0.2)
        ax.set_title(f"{objective}: greedy return ({band})", fontsize=9)
        ax.set_xlabel("trial")
        if ax.get_legend_handles_labels()[0] and (ax is axes[0] or not axes[0].get_legend_handles_labels()[0]):
            ax.legend(fontsize=7)  # on the first panel that draws a curve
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
            values = next((vs for a, o, vs in rows if a == arm and o == objective), None)
            if values is None:  # a stock learner of another objective
                continue
            rows_y = [i + 0.5 * (k - (len(values) - 1) / 2) / max(len(values), 1) for k in range(len(values))]  # one row per seed
            ax.plot([v for v in values if v is not None], [y for v, y in zip(values, rows_y) if v is not None], "o", color=f"C{i}", alpha=0.7)
            ax.plot([edge for v in values if v is None], [y for v, y in zip(values, rows_y) if v is None], "x", color="black")
        ax.set_xlim(-0.03 * edge, edge * 1.05)
        ax.set_yticks(range(len(arms)), arms, fontsize=7)
        ax.set_title(f"{objective}: trials to threshold, one dot per seed (x: never)", fontsize=9)
        ax.set_xlabel("trial")
    fig.tight_layout()
    save_figure(fig, path)


def plot_optimum(world: World, result: dict, paths: dict, path: str | Path) -> None:
    """The reference optimum's plans (pymunk replays) on the world map, one panel per objective."""
    from types import SimpleNamespace

    episodes = [
        SimpleNamespace(behaviour=name, trajectory={"x": p[:, 0], "y": p[:, 1]}, reached=result[name]["reached"], time_s=result[name]["time_s"],
                        energy=result[name]["energy"], danger_time_s=result[name]["danger_time_s"])
        for name, p in paths.items()
    ]
    plot_trajectories(world, episodes, path)


def _thousands(ax) -> None:
    """Environment steps on the x axis as 50k, 100k, ..."""
    from matplotlib.ticker import FuncFormatter

    ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x / 1000:g}k" if x else "0"))


OWN_METRIC = {"energy": ("energy", "energy of the greedy route"), "hasty": ("time_s", "time of the greedy route [s]"),
              "safe": ("min_danger_distance_m", "greedy route's least distance from danger [m]")}
"""each objective's own score on its greedy route, as the claims judge it"""


def plot_score_curves(ax, objective: str, series: list[tuple[str, np.ndarray, np.ndarray]], constant: dict | None, optimum: dict | None) -> None:
    """On `ax`: each (label, env steps, own score) series of the greedy route against environment steps,
    and the best constant's and the optimum's score as lines."""
    key, label = OWN_METRIC[objective]
    for i, (name, steps, values) in enumerate(series):
        ax.plot(steps, values, "o-", color=f"C{i}", markersize=3, linewidth=1, label=name)
    if constant is not None:
        ax.axhline(constant[key], color="black", linestyle="--", linewidth=1, label=f"best constant {constant[key]:.4g}")
    if optimum is not None and optimum.get(key) is not None:
        ax.axhline(optimum[key], color="tab:green", linestyle=":", linewidth=1.5, label=f"reference optimum {optimum[key]:.4g}")
    ax.set_xlabel("environment steps")
    _thousands(ax)
    ax.set_ylabel(label, fontsize=8)
    ax.set_title(objective, fontsize=10)
    ax.legend(fontsize=7)


def plot_peer_curve(evals: list[dict], objective: str, constant: dict, optimum: dict | None, name: str, path: str | Path) -> None:
    """A stock learner's learning curve: its greedy route's own score and its greedy return against environment steps."""
    steps = np.array([int(r["env_steps"]) for r in evals])
    key, _ = OWN_METRIC[objective]
    fig, axes = subplots(1, 2, figsize=(10, 3.6))
    plot_score_curves(axes[0], objective, [(name, steps, np.array([float(r[key]) for r in evals]))], constant, optimum)
    axes[1].plot(steps, [float(r[f"return_{objective}"]) for r in evals], "o-", color="C0", markersize=3)
    axes[1].set_xlabel("environment steps")
    _thousands(axes[1])
    axes[1].set_ylabel(f"greedy return ({objective} reward)", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def plot_step_curves(curves: dict, titles: dict, lines: dict, world: str, path: str | Path) -> None:
    """Per objective, each group's greedy own figure against environment steps ({objective: {group:
    [(steps, values) per run]}}): every run thin, the median over runs bold; `lines[objective]`:
    (best constant, reference optimum), either None."""
    fig, axes = subplots(1, len(curves), figsize=(5.2 * len(curves), 3.8), squeeze=False)
    for ax, (objective, by_group) in zip(axes[0], curves.items()):
        for i, (group, runs) in enumerate(by_group.items()):
            for steps, values in runs:
                ax.plot(steps, values, color=f"C{i}", alpha=0.25, linewidth=0.8)
            length = min(len(s) for s, _ in runs)
            ax.plot(runs[0][0][:length], np.median(np.stack([v[:length] for _, v in runs]), axis=0), color=f"C{i}", linewidth=2,
                    label=f"{group} (median of {len(runs)})")
        constant, optimum = lines.get(objective, (None, None))
        if constant is not None:
            ax.axhline(constant, color="black", linestyle="--", linewidth=1, label="best constant")
        if optimum is not None:
            ax.axhline(optimum, color="tab:green", linestyle=":", linewidth=1.5, label="reference optimum")
        ax.set_title(f"{world}: {objective}", fontsize=10)
        ax.set_xlabel("environment steps of training")
        _thousands(ax)
        ax.set_ylabel(f"greedy route: {titles[objective]}", fontsize=8)
        ax.legend(fontsize=6)
    fig.tight_layout()
    save_figure(fig, path)
