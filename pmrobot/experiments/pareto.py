"""`pmrobot pareto`: what the learned behaviours, and selectors mixing them, achieve on the objectives'
own metrics, as points in (time, energy, danger exposure), all to be minimised.

Per run (a trained seed), each point is one greedy rollout (the environment is deterministic, so
one is all there is): the three pure behaviours, the controller alone, every weight vector of a
simplex grid (`weights_grid` divisions per axis, the vertices being the pure behaviours) and every
rules file given. Points from other methods (`--peer`, e.g. MORL-Baselines' Envelope) come as JSON.

Only rollouts that reach the target count. The non-dominated set is taken per run and method, and
its hypervolume against one reference point for the whole call: per axis, 1.1 x the largest value
of any counted point of any run or method, and every axis divided by it, so a hypervolume is the
fraction of the box [0, ref] that the front dominates (1 would be a point at the origin). The
hypervolume is computed exactly by moocore (`moocore.hypervolume`); the tests check it against
pymoo's `HV` where pymoo is installed.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np

from pmrobot.env.rewards import OBJECTIVES

METRICS = ("time_s", "energy", "exposure_m")
EXTRA_METRICS = ("danger_time_s", "min_danger_distance_m")  # reported beside the objectives, not part of the front
METRIC_LABELS = {"time_s": "time [s]", "energy": "energy [torque s]", "exposure_m": "danger exposure [m at the edge]"}
REFERENCE_FACTOR = 1.1


class ParetoError(Exception):
    """A peer file cannot be used (its message says why)."""


def simplex_weights(divisions: int) -> list[tuple[float, float, float]]:
    """Every (w_e, w_h, w_s) with entries k / divisions summing to 1."""
    out = []
    for i, j in itertools.product(range(divisions + 1), repeat=2):
        if i + j <= divisions:
            out.append((i / divisions, j / divisions, (divisions - i - j) / divisions))
    return out


def non_dominated(points: np.ndarray) -> np.ndarray:
    """Mask of the rows no other row dominates (<= in every metric, < in one); minimisation."""
    points = np.asarray(points, dtype=float)
    keep = np.ones(len(points), dtype=bool)
    for i, p in enumerate(points):
        dominated = np.all(points <= p, axis=1) & np.any(points < p, axis=1)
        keep[i] = not dominated.any()
    return keep


def hypervolume(points: np.ndarray, reference: np.ndarray) -> float:
    """Exact hypervolume of `points` (minimised) against `reference`, every axis divided by it; points
    beyond the reference in any axis add nothing."""
    import moocore

    points = np.asarray(points, dtype=float)
    reference = np.asarray(reference, dtype=float)
    if len(points) == 0:
        return 0.0
    scaled = points / reference
    inside = np.all(scaled < 1.0, axis=1)
    if not inside.any():
        return 0.0
    return float(moocore.hypervolume(scaled[inside], ref=np.ones(points.shape[1])))


def run_points(run_dir: str | Path, divisions: int, rules: list[str | Path]) -> dict:
    """The points of one trained run: {"seed", "world", "points": [{"method", "label", "kind", ...metrics}]}."""
    from pmrobot.experiments.evaluation import episode_metrics
    from pmrobot.learn.build import load_learner
    from pmrobot.learn.policy import Policy
    from pmrobot.learn.rollouts import evaluate_greedy, run_policy
    from pmrobot.learn.selection import Weights, load_rules

    cfg, env, learner = load_learner(Path(run_dir))
    points = []
    gammas = np.asarray(cfg.learner.gammas()[: len(OBJECTIVES)], dtype=float)
    obs0, _ = env.reset()
    q0 = learner.q_grid(learner.state_inputs(obs0[None]))[0].astype(float)  # (objectives, candidates) at the start

    def add(kind: str, label: str, ep) -> None:
        m = episode_metrics(ep)
        method = "controller alone" if kind == "controller" else "vector Q-net"
        point = {"method": method, "kind": kind, "label": label, "reached": m["reached"]}
        point.update({k: m[k] for k in METRICS + EXTRA_METRICS})
        if ep.in_charge_s is not None:
            point["in_charge_s"], point["switches"] = ep.in_charge_s, ep.switches
        if kind != "controller":  # what each Q_k predicted at the start, and what the rollout returned
            tr = ep.trajectory
            u_q = np.array([tr["u_r"][0] - tr["u_cr"][0], tr["u_l"][0] - tr["u_cl"][0]])
            first = int(np.argmin(np.abs(learner.grid - u_q).sum(axis=1)))
            rewards = np.asarray(tr["rewards"], dtype=float)
            discounts = gammas[None, :] ** np.arange(len(rewards))[:, None]
            point["q_start"] = dict(zip(OBJECTIVES, map(float, q0[:, first])))
            point["discounted_return"] = dict(zip(OBJECTIVES, map(float, (discounts * rewards).sum(axis=0))))
        points.append(point)

    for ep in evaluate_greedy(env, learner, record=True):
        add("controller" if ep.behaviour.startswith("potential_field") else "behaviour", ep.behaviour, ep)
    for w in simplex_weights(divisions):
        if max(w) < 1.0:  # the vertices are the pure behaviours
            selector = Weights(w)
            add("weights", selector.name, run_policy(env, Policy(learner, selector, cfg, env.world), record=True))
    for path in rules:
        selector = load_rules(path)
        add("rules", selector.name, run_policy(env, Policy(learner, selector, cfg, env.world), record=True))
    return {"run": str(run_dir), "seed": cfg.seed, "world": env.world.name, "recipe": cfg.recipe, "points": points}


def load_peer(path: str | Path) -> dict:
    """A peer method's points (JSON written by pmrobot envelope): {"method", "runs": [{"seed",
    "points": [{"label", "reached", "time_s", "energy", "exposure_m"}]}], ...}."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        method = str(data["method"])
        runs = []
        for run in data["runs"]:
            points = []
            for p in run["points"]:
                point = {"method": method, "kind": "peer", "label": str(p["label"]), "reached": bool(p["reached"])}
                point.update({k: float(p[k]) for k in METRICS})
                points.append(point)
            runs.append({"run": str(path), "seed": int(run["seed"]), "world": str(data.get("world", "")), "points": points})
    except OSError as exc:
        raise ParetoError(f"{path}: cannot read the file: {exc.strerror or exc}") from None
    except (ValueError, KeyError, TypeError) as exc:
        raise ParetoError(f"{path}: not a peer points file ({type(exc).__name__}: {exc})") from None
    return {"method": method, "runs": runs, "meta": {k: v for k, v in data.items() if k not in ("runs",)}}


def pareto(run_dirs: list[str | Path], divisions: int = 4, rules: list[str | Path] = (), peers: list[str | Path] = ()) -> dict:
    """Every run's points, each method's front and hypervolume per seed, and the summary."""
    from pmrobot.experiments.runstats import ci95

    peer_data = [load_peer(p) for p in peers]  # a bad peer file is said before any rollout
    runs = [run_points(d, divisions, list(rules)) for d in run_dirs]
    all_runs = runs + [r for peer in peer_data for r in peer["runs"]]
    counted = [[p[k] for k in METRICS] for r in all_runs for p in r["points"] if p["reached"]]
    if not counted:
        reference = np.ones(len(METRICS))
    else:
        reference = REFERENCE_FACTOR * np.max(np.asarray(counted), axis=0)
    methods: dict[str, list[dict]] = {}
    for r in all_runs:
        by_method: dict[str, list[dict]] = {}
        for p in r["points"]:
            by_method.setdefault(p["method"], []).append(p)
        for method, points in by_method.items():
            reached = [p for p in points if p["reached"]]
            values = np.asarray([[p[k] for k in METRICS] for p in reached]).reshape(-1, len(METRICS))
            mask = non_dominated(values) if len(values) else np.zeros(0, dtype=bool)
            for p, on_front in zip(reached, mask):
                p["front"] = bool(on_front)
            for p in points:
                p.setdefault("front", False)
            methods.setdefault(method, []).append(
                {"seed": r["seed"], "points": len(points), "reached": len(reached), "front": int(mask.sum()),
                 "hypervolume": hypervolume(values[mask], reference) if len(values) else 0.0}
            )
    summary = {}
    for method, rows in methods.items():
        hv = np.asarray([row["hypervolume"] for row in rows])
        summary[method] = {
            "seeds": [row["seed"] for row in rows], "hypervolume_mean": float(hv.mean()), "hypervolume_ci95": float(ci95(hv)),
            "per_seed": rows,
        }
    by_label: dict[tuple[str, str], list[dict]] = {}
    for r in all_runs:
        for p in r["points"]:
            by_label.setdefault((p["method"], p["label"]), []).append(p)
    labels = []
    for (method, label), points in by_label.items():
        row = {"method": method, "label": label, "kind": points[0]["kind"], "seeds": len(points), "reached": sum(p["reached"] for p in points)}
        for key in METRICS + EXTRA_METRICS:
            values = np.asarray([p[key] for p in points if key in p], dtype=float)
            if len(values):
                row[key] = {"mean": float(values.mean()), "ci95": float(ci95(values))}
        switches = [p["switches"] for p in points if "switches" in p]
        if switches:
            row["switches_mean"] = float(np.mean(switches))
        labels.append(row)
    gap = q_prediction_gap([p for r in runs for p in r["points"]])
    return {
        "metrics": list(METRICS),
        "q_prediction_gap": gap,
        "by_label": labels,
        "reference_point": dict(zip(METRICS, map(float, reference))),
        "reference_rule": f"{REFERENCE_FACTOR} x the largest value of any point that reached the target, per metric; axes divided by it",
        "weights_grid": divisions,
        "rules": [str(r) for r in rules],
        "runs": all_runs,
        "methods": summary,
        "peers": [peer["meta"] for peer in peer_data],
    }


def q_prediction_gap(points: list[dict]) -> dict:
    """How far each Q_k's value at the start is from the discounted return of objective k that the
    rollout actually collected: for behaviour k driving alone (the policy Q_k values), and for the
    weighted mixtures (which it does not). Mean absolute error over points, and relative to the mean
    absolute return."""
    out = {}
    for k in OBJECTIVES:
        for group, select in (("own behaviour", lambda p, k=k: p["kind"] == "behaviour" and p["label"] == k),
                              ("mixtures", lambda p: p["kind"] == "weights")):
            chosen = [p for p in points if select(p) and "q_start" in p]
            if not chosen:
                continue
            errors = np.array([p["q_start"][k] - p["discounted_return"][k] for p in chosen])
            scale = np.mean([abs(p["discounted_return"][k]) for p in chosen])
            out.setdefault(k, {})[group] = {
                "points": len(chosen), "mean_abs_error": float(np.abs(errors).mean()),
                "relative": float(np.abs(errors).mean() / scale) if scale > 0 else float("nan"),
            }
    return out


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
            f"{cell('energy', '.4f', 19)}{cell('exposure_m', '.3f', 16)}{cell('min_danger_distance_m', '.2f', 18)}"
        )
    lines += ["", f"{'seed':>4}  {'method':<14}{'point':<28}{'reached':>8}{'time [s]':>10}{'energy':>9}{'exposure':>10}  front"]
    for r in result["runs"]:
        for p in r["points"]:
            lines.append(
                f"{r['seed']:>4}  {p['method'][:13]:<14}{p['label'][:27]:<28}{'yes' if p['reached'] else 'no':>8}{p['time_s']:>10.1f}"
                f"{p['energy']:>9.4f}{p['exposure_m']:>10.3f}  {'*' if p['front'] else ''}"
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

    from pmrobot.experiments.plots import BEHAVIOUR_COLOURS, save_figure, subplots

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
    handles.append(Line2D([], [], marker="o", linestyle="", markerfacecolor="none", markeredgecolor="black", label="on its seed's front"))
    axes[2].legend(handles=handles, fontsize=7, loc="upper right")
    worlds = sorted({r["world"] for r in result["runs"] if r["world"]})
    seeds = sorted({r["seed"] for r in result["runs"]})
    hv = "; ".join(f"{m}: HV {s['hypervolume_mean']:.3f} ± {s['hypervolume_ci95']:.3f}" for m, s in result["methods"].items())
    fig.suptitle(f"{', '.join(worlds)}: greedy rollouts, seeds {', '.join(map(str, seeds))}  ({hv})", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)
