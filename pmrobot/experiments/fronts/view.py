"""What `pmrobot pareto` shows: its Markdown tables (`format_pareto`) and its figure (`plot_pareto`),
from the result of `pmrobot.experiments.fronts.pareto.pareto`."""

from __future__ import annotations

from pathlib import Path

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.experiments.fronts.front import METRIC_LABELS


def format_pareto(result: dict) -> str:
    ref = result["reference_point"]
    lines = [
        "reference point: " + ", ".join(f"{k} {v:.4g}" for k, v in ref.items()) + f"  ({result['reference_rule']})",
        "",
        f"{'method':<27}{'seeds':>6}{'hypervolume (mean ± 95% CI)':>30}   front size per seed",
    ]
    for method, s in result["methods"].items():
        fronts = " ".join(str(row["front"]) for row in s["per_seed"])
        lines.append(f"{method:<27}{len(s['seeds']):>6}{s['hypervolume_mean']:>20.4f} ± {s['hypervolume_ci95']:<7.4f}   {fronts}")
    lines += ["", "Q_k at the start against the discounted return of objective k collected (mean |error|, relative):"]
    for k, groups in result["q_prediction_gap"].items():
        parts = [f"{g} {v['mean_abs_error']:.3f} ({100 * v['relative']:.0f} %, {v['points']} points)" for g, v in groups.items()]
        lines.append(f"  {k:<7} " + "; ".join(parts))
    lines += ["", "mean ± 95 % CI over seeds:", f"{'method':<17}{'point':<26}{'reached':>8}{'time [s]':>15}{'energy':>19}{'exposure [m]':>16}{'min danger d [m]':>18}"]
    for row in result["by_label"]:
        def cell(key, fmt, width, row=row):
            v = row.get(key)
            return f"{format(v['mean'], fmt)} ± {format(v['ci95'], fmt)}".rjust(width) if v else "".rjust(width)

        lines.append(
            f"{row['method'][:16]:<17}{row['label'][:25]:<26}{str(row['reached']) + '/' + str(row['seeds']):>8}{cell('time_s', '.2f', 15)}"
            f"{cell('energy', '.4g', 19)}{cell('exposure_m', '.3f', 16)}{cell('min_danger_distance_m', '.2f', 18)}"
        )
    if result.get("references"):
        lines += ["", "references, not counted in any hypervolume (best constant u_q per behaviour; reference optimum per objective):"]
        for p in result["references"]:
            exposure = "-" if p.get("exposure_m") is None else f"{p['exposure_m']:.3f}"
            lines.append(f"  {p['label']:<24}{'yes' if p['reached'] else 'no':>5}{p['time_s']:>10.1f} s{p['energy']:>9.4g}{exposure:>10}")
    lines += ["", f"{'seed':>4}  {'method':<14}{'point':<28}{'reached':>8}{'time [s]':>10}{'energy':>9}{'exposure':>10}  front"]
    for r in result["runs"]:
        for p in r["points"]:
            lines.append(
                f"{r['seed']:>4}  {p['method'][:13]:<14}{p['label'][:27]:<28}{'yes' if p['reached'] else 'no':>8}{p['time_s']:>10.1f}"
                f"{p['energy']:>9.4g}{p['exposure_m']:>10.3f}  {'*' if p['front'] else ''}"
            )
    return "\n".join(lines)


KIND_STYLE = {
    "behaviour": {"marker": "o", "s": 60},
    "controller": {"marker": "s", "s": 50, "color": "tab:gray"},
    "weights": {"marker": ".", "s": 40, "color": "tab:purple"},
    "rules": {"marker": "*", "s": 140, "color": "black"},
    "peer": {"marker": "x", "s": 45, "color": "tab:orange"},
}


def plot_pareto(result: dict, path: str | Path) -> None:
    """Three projections of every point that reached the target, by kind; fronts' points ringed."""
    from matplotlib.lines import Line2D

    from pmrobot.env.drawing import BEHAVIOUR_COLOURS, save_figure, subplots

    pairs = [("time_s", "energy"), ("time_s", "exposure_m"), ("energy", "exposure_m")]
    fig, axes = subplots(1, 3, figsize=(15, 4.6))
    for ax, (x, y) in zip(axes, pairs):
        for r in result["runs"]:
            for p in r["points"]:
                if not p["reached"]:
                    continue
                style = dict(KIND_STYLE[p["kind"]])
                if p["kind"] == "behaviour":
                    style["color"] = BEHAVIOUR_COLOURS[p["label"]]
                ax.scatter(p[x], p[y], alpha=0.8, **style)
                if p["front"]:
                    ax.scatter(p[x], p[y], s=style["s"] * 2.2, facecolors="none", edgecolors="black", linewidths=0.5)
        for p in result.get("references", []):
            if p["reached"] and p.get(x) is not None and p.get(y) is not None:
                colour = BEHAVIOUR_COLOURS[p["label"].split("_", 1)[1]]
                if p["kind"] == "constant":
                    ax.scatter(p[x], p[y], marker="D", s=55, facecolors="none", edgecolors=colour, linewidths=1.5)
                else:
                    ax.scatter(p[x], p[y], marker="P", s=110, color=colour, edgecolors="black", linewidths=0.8)
        ax.set_xlabel(METRIC_LABELS[x])
        ax.set_ylabel(METRIC_LABELS[y])
        ax.grid(alpha=0.3)
    handles = [Line2D([], [], marker="o", linestyle="", color=BEHAVIOUR_COLOURS[b], label=b) for b in OBJECTIVES]
    present = {p["kind"] for r in result["runs"] for p in r["points"]}
    names = {"controller": "controller alone", "weights": "weights (simplex grid)", "rules": "rules", "peer": "peer"}
    for kind in ("controller", "weights", "rules", "peer"):
        if kind in present:
            st = KIND_STYLE[kind]
            label = names[kind] if kind != "peer" else ", ".join(sorted({p["method"] for r in result["runs"] for p in r["points"] if p["kind"] == "peer"}))
            handles.append(Line2D([], [], marker=st["marker"], linestyle="", color=st["color"], label=label))
    kinds = {p["kind"] for p in result.get("references", [])}
    if "constant" in kinds:
        handles.append(Line2D([], [], marker="D", linestyle="", markerfacecolor="none", markeredgecolor="black", label="best constant u_q (its behaviour's colour)"))
    if "optimum" in kinds:
        handles.append(Line2D([], [], marker="P", linestyle="", color="gray", markeredgecolor="black", label="reference optimum (its objective's colour)"))
    handles.append(Line2D([], [], marker="o", linestyle="", markerfacecolor="none", markeredgecolor="black", label="on its seed's front"))
    axes[2].legend(handles=handles, fontsize=7, loc="upper right")
    worlds = sorted({r["world"] for r in result["runs"] if r["world"]})
    seeds = sorted({r["seed"] for r in result["runs"]})
    hv = "; ".join(f"{m}: HV {s['hypervolume_mean']:.3f} ± {s['hypervolume_ci95']:.3f}" for m, s in result["methods"].items())
    fig.suptitle(f"{', '.join(worlds)}: greedy rollouts, seeds {', '.join(map(str, seeds))}  ({hv})", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)
