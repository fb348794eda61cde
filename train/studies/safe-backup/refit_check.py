"""Where a finished run's spread comes from (issue 35's refit check): its last checkpoint's net and store
loaded, the greedy behaviours driven as trained, after one more refit from the last weights on each of
several new minibatch streams, and after fitting a fresh random init on the same store (the refits of
fit_iterations each, as many as `--fresh-refits`), each with several inits. If the refits from the last
weights stay near the run as trained and the fresh inits all land elsewhere, the run's values came from
its history of nets, not from what its store holds.

    python train/studies/safe-backup/refit_check.py RUN_DIR... [--streams 4] [--inits 3] [--fresh-refits 20] [--out F.md]

Each RUN_DIR is a finished fitted-learner run folder (its checkpoint.pt holds the store). Prints a
Markdown table: per run, the safe behaviour's nearest approach to danger [m] (contacts in brackets)
and the energy and hasty behaviours' energy and time, as trained, over the refits and over the inits.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from pmrobot.learn.build import load_learner
from pmrobot.learn.fitted import FittedLearner, FittedQNet
from pmrobot.learn.rollouts import evaluate_greedy
from pmrobot.learn.runfolder import load_checkpoint

STREAM = 9035
"""the minibatch streams of the check: generator (seed, STREAM, k), never one a run draws"""


def drive(env, learner) -> dict:
    e, h, s = evaluate_greedy(env, learner)[:3]
    return {"safe_m": s.min_danger_distance_m, "safe_contacts": s.collisions, "safe_reached": s.reached,
            "energy": e.energy, "hasty_s": h.time_s, "all_arrive": e.reached and h.reached and s.reached}


def check(run: Path, streams: int, inits: int, fresh_refits: int) -> dict:
    cfg, env, learner = load_learner(run)
    if not isinstance(learner, FittedLearner):
        raise SystemExit(f"{run}: not a fitted-learner run (learner.kind: {cfg.learner.kind})")
    state = load_checkpoint(run / "checkpoint.pt")
    if state["trial"] != cfg.trials:
        raise SystemExit(f"{run}: its checkpoint is at trial {state['trial']} of {cfg.trials}: not finished")
    learner.load_state_dict(state["learner"])
    seed, lr = cfg.seed, cfg.learner.fit_lr * cfg.learner.fit_lr_final_factor
    saved = learner.net.parameters(0)  # copies of the last weights
    out = {"run": run.name, "iterations": cfg.learner.fit_iterations, "trained": drive(env, learner), "refit": [], "fresh": []}
    for k in range(streams):
        learner.load_net(saved)
        learner.fit_rngs[0] = np.random.default_rng([seed, STREAM, k])
        learner.refit(0, lr)
        out["refit"].append(drive(env, learner))
    for k in range(inits):
        learner.net = FittedQNet(cfg.learner, learner.net.state_inputs, learner.objectives, (seed * 1000 + STREAM + k,))
        learner.fit_rngs[0] = np.random.default_rng([seed, STREAM, 100 + k])
        for _ in range(fresh_refits):
            learner.refit(0, cfg.learner.fit_lr)
        out["fresh"].append(drive(env, learner))
    out["store"] = len(learner.stores[0])
    return out


def span(rows: list[dict], key: str, digits: int) -> str:
    values = [f"{r[key]:.{digits}f}" for r in rows]
    low, high = min(values, key=float, default="—"), max(values, key=float, default="—")
    return low if low == high else f"{low}–{high}"


def safe_cell(rows: list[dict]) -> str:
    contacts = sum(r["safe_contacts"] for r in rows)
    return span(rows, "safe_m", 2) + (f" ({contacts} contact{'s' if contacts > 1 else ''})" if contacts else "")


def table(results: list[dict], streams: int, inits: int, fresh_refits: int, iterations: int) -> str:
    lines = [
        f"| run | store | safe as trained [m] | safe refitted from its last weights, {streams} streams [m] | safe fitted from a fresh init, "
        f"{fresh_refits * iterations} iterations, {inits} inits [m] | energy as trained / refitted / fresh | hasty [s] as trained / refitted / fresh |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in results:
        t = r["trained"]
        lines.append(
            f"| {r['run']} | {r['store']:,} | {safe_cell([t])} | "
            f"{safe_cell(r['refit'])} | {safe_cell(r['fresh'])} | {t['energy']:.4f} / {span(r['refit'], 'energy', 4)} / {span(r['fresh'], 'energy', 4)} | "
            f"{t['hasty_s']:.1f} / {span(r['refit'], 'hasty_s', 1)} / {span(r['fresh'], 'hasty_s', 1)} |"
        )
    arrive = sum(x["all_arrive"] for r in results for x in [r["trained"], *r["refit"], *r["fresh"]])
    total = sum(1 + len(r["refit"]) + len(r["fresh"]) for r in results)
    lines.append("")
    lines.append(f"All three behaviours arrive in {arrive} of the {total} nets driven.")
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--streams", type=int, default=4)
    parser.add_argument("--inits", type=int, default=3)
    parser.add_argument("--fresh-refits", type=int, default=20)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    results = [check(run, args.streams, args.inits, args.fresh_refits) for run in args.runs]
    text = table(results, args.streams, args.inits, args.fresh_refits, results[0]["iterations"])
    print(text)
    if args.out is not None:
        args.out.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
