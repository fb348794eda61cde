"""The `pmrobot` command: thin wrappers that parse options and call the library."""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from pmrobot.files.atomic import OutputExists, check_writable
from pmrobot.files.yamlread import FileProblems
from pmrobot.world.worldfile import WorldError, load_world


class UsageError(Exception):
    """A bad option or argument; reported in one line, exit status 1."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse would exit with status 2 and a usage dump
        raise UsageError(f"{self.prog}: {message} (see {self.prog} --help)")


def _cmd_worlds(args) -> int:
    from pmrobot.world.worldfile import shipped_worlds

    for name, path in shipped_worlds().items():
        world = load_world(path)
        (w, h), kinds = world.size, [r.kind for r in world.regions]
        counts = ", ".join(f"{kinds.count(k)} {k}" for k in ("obstacle", "slippery", "danger") if kinds.count(k))
        size = f"{w:g} x {h:g} m"
        print(f"{name:<10} {size:<10} {counts or 'no regions'}: {world.description or '(no description)'}")
        if args.paths:
            print(f"{'':<10} {path}")
    return 0


def _cmd_check_world(args) -> int:
    from pmrobot.env.fields import NoRoute
    from pmrobot.env.world_env import EnvConfig, world_fields

    bad = 0
    for path in args.worlds:
        try:
            world = load_world(path)
        except WorldError as exc:
            bad += 1
            for problem in exc.problems:
                print(problem, file=sys.stderr)
            continue
        try:
            fields = world_fields(EnvConfig(), world)
        except NoRoute as exc:
            bad += 1
            for problem in exc.problems:
                print(problem, file=sys.stderr)
            continue
        kinds = {k: len(world.of_kind(k)) for k in ("obstacle", "slippery", "danger")}
        (x0, y0), (x1, y1) = world.bounds
        print(
            f"{path}: ok: '{world.name}', {x1 - x0:g} x {y1 - y0:g} m, "
            f"{kinds['obstacle']} obstacle, {kinds['slippery']} slippery, {kinds['danger']} danger; "
            f"start {list(world.start_position)} -> target {list(world.target_position)}, "
            f"route {fields.value('distance', world.start_position):.1f} m"
        )
    return 1 if bad else 0


def _cmd_show_world(args) -> int:
    from pmrobot.experiments.plots import plot_field, plot_world

    world = load_world(args.world)
    check_writable(args.output, args.force)
    if args.field:
        from pmrobot.env.fields import OBJECTIVE_FIELDS
        from pmrobot.env.world_env import EnvConfig, world_fields
        from pmrobot.learn.config import load_config

        env_cfg = load_config(args.config).env if args.config else EnvConfig()
        plot_field(world, world_fields(env_cfg, world), OBJECTIVE_FIELDS.get(args.field, args.field), args.output, args.field)
    else:
        plot_world(world, args.output)
    print(f"wrote {args.output}")
    return 0


def _cmd_schema(args) -> int:
    from pmrobot.world.schema import world_schema

    print(json.dumps(world_schema(), indent=2))
    return 0


def _cmd_validate_dynamics(args) -> int:
    from pmrobot.physics.crosscheck import format_table, report, validate_dynamics

    world = load_world(args.world) if args.world else None
    if args.plot:
        check_writable(args.plot, args.force)
    results = validate_dynamics(world, dt=args.dt, substeps=args.substeps, adaptive=not args.fixed_substeps)
    summary = report(results)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(format_table(results))
    if args.plot:
        from pmrobot.experiments.plots import plot_crosscheck

        plot_crosscheck(results, args.plot)
        if not args.json:
            print(f"wrote {args.plot}")
    return 0 if summary["passed"] else 1


def _progress_printer():
    """A one-line progress bar on stderr (a line every 50 trials when stderr is not a terminal):
    trials done, the behaviour running (* a random-action trial), each behaviour's own return over
    its last 20 trials, trials per second and time left."""
    tty = sys.stderr.isatty()
    returns: dict[str, list[float]] = {}

    def show(count: int, total: int, episode, rate: float) -> None:
        from pmrobot.env.rewards import OBJECTIVES

        history = returns.setdefault(episode.behaviour + (" random" if episode.random else ""), [])
        history.append(float(episode.returns[OBJECTIVES.index(episode.behaviour)]))
        del history[:-20]
        if not tty and count % 50 and count != total:
            return
        eta = (total - count) / rate if rate > 0 else 0.0
        running = " ".join(f"{name[0].upper()}{'*' if 'random' in name else ''} {sum(v) / len(v):+.0f}" for name, v in sorted(returns.items()))
        name = episode.behaviour + ("*" if episode.random else "")
        _print_bar(count, total, f"{count}/{total} {name:<7} | return {running} | {rate:.0f}/s, {eta:.0f} s left", tty)

    return show


def _print_bar(done: int, total: int, text: str, tty: bool) -> None:
    """One progress line on stderr: redrawn in place on a terminal, a new line otherwise."""
    filled = int(20 * done / total)
    line = f"[{'#' * filled}{'.' * (20 - filled)}] {text}"
    print(("\r" + line) if tty else line, end="" if tty and done < total else "\n", file=sys.stderr, flush=True)


def _parse_weights(text: str) -> tuple[float, float, float]:
    from pmrobot.learn.selection import Weights

    try:
        values = tuple(float(x) for x in text.split(","))
        Weights(values)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc}" if "weights" in str(exc) else f"{text!r}: expected three numbers such as 1,2,1") from None
    return values


def _parse_seeds(text: str) -> tuple[int, ...]:
    from pmrobot.learn.config import parse_seeds

    try:
        return parse_seeds(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _cmd_train(args) -> int:
    from pmrobot.learn.config import TrainConfig, load_config
    from pmrobot.learn.training import default_run_dir, train_seeds

    if args.resume:
        if args.world or args.config or args.seed is not None or args.seeds or args.out or args.no_cross_criticism:
            raise UsageError("pmrobot train: --resume DIR continues a run as it was configured; give only --trials with it")
        run_dirs = [Path(d) for d in args.resume]
        cfgs = [load_config(d / "config.yaml") for d in run_dirs]
        if args.trials is not None:
            cfgs = [dataclasses.replace(cfg, trials=args.trials) for cfg in cfgs]
        world_path = None
    else:
        if args.world is None:
            raise UsageError("pmrobot train: give a WORLD file (or --resume DIR)")
        if args.seed is not None and args.seeds:
            raise UsageError("pmrobot train: give --seed or --seeds, not both")
        world = load_world(args.world)
        cfg = load_config(args.config) if args.config else TrainConfig()
        if args.trials is not None:
            cfg = dataclasses.replace(cfg, trials=args.trials)
        if args.no_cross_criticism:
            cfg = dataclasses.replace(cfg, learner=dataclasses.replace(cfg.learner, cross_criticism=False))
        seeds = args.seeds or (cfg.seed if args.seed is None else args.seed,)
        cfgs = [dataclasses.replace(cfg, seed=seed) for seed in seeds]
        if args.seeds:  # one run folder per seed, under --out if given
            run_dirs = [Path(args.out) / f"seed{c.seed}" if args.out else default_run_dir(world, c) for c in cfgs]
        else:
            run_dirs = [Path(args.out) if args.out else default_run_dir(world, cfgs[0])]
        world_path = args.world
    cfg = cfgs[0]
    seeds_text = ", ".join(str(c.seed) for c in cfgs)
    where = run_dirs[0] if len(run_dirs) == 1 else f"{len(run_dirs)} run folders: " + " ".join(map(str, run_dirs))
    print(f"training {cfg.trials} trials, recipe {cfg.recipe}, seed{'s' if len(cfgs) > 1 else ''} {seeds_text}, cross-criticism {'on' if cfg.learner.cross_criticism else 'off'} -> {where}", file=sys.stderr)
    from pmrobot.learn.livelog import LiveLogError

    try:
        train_seeds(
            world_path, cfgs, run_dirs, resume=bool(args.resume), progress=None if args.quiet else _progress_printer(),
            tensorboard=args.tensorboard,
        )
    except LiveLogError as exc:
        raise UsageError(f"pmrobot train: {exc}") from None
    except KeyboardInterrupt:
        again = " ".join(str(d) for d in run_dirs)
        print(f"\ninterrupted: every finished trial is checkpointed; continue with: pmrobot train --resume {again}", file=sys.stderr)
        return 130
    for run_dir in run_dirs:
        print(f"done: {run_dir}  (next: pmrobot evaluate {run_dir})")
    return 0


def _cmd_evaluate(args) -> int:
    from pmrobot.experiments.evaluation import evaluate_run, format_evaluation

    if args.selector and args.weights:
        raise UsageError("pmrobot evaluate: give --selector or --weights, not both")
    result = evaluate_run(args.run_dir, figures=not args.no_figures, selector=args.selector or args.weights)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(format_evaluation(result))
        if not args.no_figures:
            print(f"\nfigures: {args.run_dir}/trajectories.png, torques.png, learning_curves.png")
    return 0


def _cmd_animate(args) -> int:
    from pmrobot.experiments.animation import AnimationError, animate, check_output

    out = args.output or str(Path(args.run_dir) / "animation.gif")
    check_writable(out, args.force)
    try:
        check_output(out)  # before the rollouts: a missing ffmpeg is said at once
        result = animate(args.run_dir, out, args.behaviour, args.fps, None if args.quiet else _frame_progress(), args.selector)
    except AnimationError as exc:
        raise UsageError(f"pmrobot animate: {exc}") from None
    print(f"{result['path']}: {result['frames']} frames at {result['fps']:g} frames/s ({', '.join(result['behaviours'])})")
    return 0


def _frame_progress():
    tty = sys.stderr.isatty()

    def show(done: int, total: int) -> None:
        if tty or done == total:
            _print_bar(done, total, f"frame {done}/{total}", tty)

    return show


def _cmd_pareto(args) -> int:
    from pmrobot.experiments.pareto import ParetoError, format_pareto, pareto, plot_pareto

    if args.output:
        check_writable(args.output, args.force)
    try:
        result = pareto(args.run_dirs, args.weights_grid, args.rules or [], args.peer or [])
    except ParetoError as exc:
        raise UsageError(f"pmrobot pareto: {exc}") from None
    if args.output:
        plot_pareto(result, args.output)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(format_pareto(result))
        if args.output:
            print(f"\nfigure: {args.output}")
    return 0


def _cmd_envelope(args) -> int:
    from pmrobot.experiments.envelope import PeerError, envelope_peer, require_morl, steps_of
    from pmrobot.files.atomic import atomic_write_text
    from pmrobot.learn.config import TrainConfig, load_config

    check_writable(args.output, args.force)
    if bool(args.steps) == bool(args.steps_of):
        raise UsageError("pmrobot envelope: give --steps N or --steps-of RUN_DIR... (one of them)")
    try:
        require_morl()
    except PeerError as exc:
        raise UsageError(f"pmrobot envelope: {exc}") from None
    world = load_world(args.world)
    cfg = load_config(args.config) if args.config else TrainConfig()
    if args.steps_of:
        pairs = steps_of(args.steps_of)
    else:
        pairs = [(seed, args.steps) for seed in (args.seeds or (cfg.seed,))]
    seeds, steps = [seed for seed, _ in pairs], [n for _, n in pairs]

    def progress(result: dict) -> None:  # written after every seed: a stopped run keeps the finished ones
        atomic_write_text(args.output, json.dumps(result, indent=2) + "\n")
        last = result["runs"][-1]
        print(f"envelope seed {last['seed']}: {last['steps']} steps in {last['wall_time_s']:.0f} s -> {args.output}", file=sys.stderr, flush=True)

    envelope_peer(world, cfg, seeds, steps, args.weights_grid, progress)
    print(f"{args.output}: {len(seeds)} seed(s), {sum(steps)} environment steps; next: pmrobot pareto RUN_DIR... --peer {args.output}")
    return 0


def _cmd_compare(args) -> int:
    from pmrobot.experiments.runstats import compare_runs, format_comparison, mean_curves

    groups = compare_runs(args.run_dirs)
    if args.json:
        print(json.dumps(groups, indent=2))
    else:
        print(format_comparison(groups))
    if args.plot:
        from pmrobot.experiments.plots import plot_group_curves

        check_writable(args.plot, args.force)
        plot_group_curves(mean_curves(groups), args.plot)
    return 0


def _cmd_sweep(args) -> int:
    from pmrobot.experiments.sweep import main_sweep

    return main_sweep(args)


def _cmd_report(args) -> int:
    from pmrobot.experiments.report import ReportError, report

    try:
        out = report(args.sweep_dir)
    except ReportError as exc:
        raise UsageError(f"pmrobot report: {exc}") from None
    print(out)
    return 0


def _cmd_bench(args) -> int:
    from pmrobot.experiments.bench import bench, format_bench
    from pmrobot.learn.config import TrainConfig, load_config

    world = load_world(args.world)
    cfg = load_config(args.config) if args.config else TrainConfig()
    result = bench(world, cfg, repeats=args.repeats, seeds=args.seeds)
    print(json.dumps(result, indent=2) if args.json else format_bench(result))
    return 0


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {text}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="pmrobot", description="Multi-dimensional Q-learning for a differential-drive robot in pymunk.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")

    p = sub.add_parser(
        "check-world",
        help="validate world files",
        description="Validate world files: a summary line per good file, every problem of a bad one. Exit 1 if any is bad.",
    )
    p.add_argument("worlds", nargs="+", metavar="WORLD", help="world files or shipped worlds' names (see pmrobot worlds)")
    p.set_defaults(run=_cmd_check_world)

    p = sub.add_parser(
        "worlds",
        help="list the shipped worlds",
        description="List the worlds installed with pmrobot, one line each: name, size, regions, description. "
        "Any command that takes a WORLD takes one of these names as well as a path.",
    )
    p.add_argument("--paths", action="store_true", help="also print where each file is")
    p.set_defaults(run=_cmd_worlds)

    p = sub.add_parser(
        "show-world", help="draw a world to a PNG", description="Draw a world: bounds, regions by kind, start pose, target."
    )
    p.add_argument("world", metavar="WORLD", help="a world file, or a shipped world's name (see pmrobot worlds)")
    p.add_argument("-o", "--output", required=True, metavar="FILE.png", help="image to write")
    p.add_argument("--force", action="store_true", help="overwrite FILE.png if it exists (default: refuse)")
    p.add_argument(
        "--field",
        choices=("energy", "hasty", "safe", "distance"),
        help="draw an objective's cost-to-go field with its streamlines instead (distance: the navigation controller's)",
    )
    p.add_argument("--config", metavar="train/X.yaml", help="the training config whose field settings to use (default: the defaults)")
    p.set_defaults(run=_cmd_show_world)

    p = sub.add_parser(
        "schema", help="print the JSON Schema of world files", description="Print the JSON Schema of world files, for editors."
    )
    p.set_defaults(run=_cmd_schema)

    p = sub.add_parser(
        "validate-dynamics",
        help="cross-check pymunk against the paper's state-space model",
        description="Drive the pymunk robot and the paper's state-space model with the same torques and "
        "compare. Exit 1 if any scenario exceeds its tolerance.",
    )
    p.add_argument(
        "--world", metavar="WORLD", help="take the robot parameters and terrain from this world (default: the paper's robot)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    p.add_argument("--plot", metavar="FILE.png", help="also draw both trajectories of every scenario")
    p.add_argument("--force", action="store_true", help="overwrite the --plot file if it exists")
    p.add_argument("--dt", type=_positive_float, default=0.1, help="control step [s] (default 0.1, the trainer's)")
    p.add_argument("--substeps", type=_positive_int, default=4, help="pymunk steps per control step near solids (default 4)")
    p.add_argument("--fixed-substeps", action="store_true", help="always --substeps pymunk steps, also far from solids")
    p.set_defaults(run=_cmd_validate_dynamics)

    p = sub.add_parser(
        "train",
        help="train the vector Q-net on a world",
        description="Train the vector Q-net with cross-criticism (the dynamics cross-check runs first; "
        "training refuses to start if it fails). Writes a run folder: config.yaml, world.yaml, "
        "metrics.csv, evals.csv, checkpoint.pt, model.pt. Ctrl-C stops at the end of the running trial, "
        "checkpointed; --resume continues it.",
    )
    p.add_argument("world", nargs="?", metavar="WORLD", help="a world file, or a shipped world's name (see pmrobot worlds) (not with --resume)")
    p.add_argument("--config", metavar="train/X.yaml", help="training configuration (default: the built-in defaults, which are train/paper.yaml)")
    p.add_argument("--trials", type=_positive_int, help="number of trials (default: the config's, 1000)")
    p.add_argument("--seed", type=int, help="random seed (default: the config's, 0)")
    p.add_argument(
        "--seeds", type=_parse_seeds, metavar="0-7",
        help="train these seeds side by side in one process, each into its own run folder (under --out DIR as DIR/seed<S>), as if trained alone",
    )
    p.add_argument("--out", metavar="DIR", help="run folder to create (default: runs/<world>-<recipe>-seed<S>, never an existing one)")
    p.add_argument("--resume", metavar="DIR", nargs="+", help="continue the run(s) in DIR from the last checkpoint (--trials extends them); several DIRs of one world and config train side by side")
    p.add_argument("--no-cross-criticism", action="store_true", help="ablation: component k learns only in behaviour k's trials")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument(
        "--tensorboard", metavar="DIR",
        help="also write live curves for TensorBoard under DIR/<run folder name> (the tensorboard extra); the CSVs stay the record",
    )
    p.set_defaults(run=_cmd_train)

    p = sub.add_parser(
        "evaluate",
        help="greedy rollouts of a trained run, with figures",
        description="Greedy rollouts of each behaviour and of the potential-field controller alone; "
        "writes evaluation.json, trajectories.png, torques.png and learning_curves.png into RUN_DIR.",
    )
    p.add_argument("run_dir", metavar="RUN_DIR", help="a folder made by pmrobot train")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    p.add_argument(
        "--selector", metavar="RULES.yaml",
        help="also drive one episode by a rules file (or a behaviour's name), reporting the time each behaviour was in charge",
    )
    p.add_argument(
        "--weights", type=_parse_weights, metavar="WE,WH,WS",
        help="also drive one episode by the argmax of the weighted, per-state normalised Q components (energy, hasty, safe)",
    )
    p.set_defaults(run=_cmd_evaluate)

    p = sub.add_parser(
        "animate",
        help="a GIF or MP4 of the learned behaviours driving",
        description="Greedy rollouts of the learned behaviours (default: all three, side by side) from start to "
        "target, with their wheel torques traced below, one frame per control step. GIF through Pillow; MP4 "
        "needs ffmpeg (on PATH, or from the video extra).",
    )
    p.add_argument("run_dir", metavar="RUN_DIR", help="a folder made by pmrobot train")
    p.add_argument(
        "--behaviour", action="append", choices=("energy", "hasty", "safe", "potential_field"),
        help="a behaviour to show (repeat for several; default: energy, hasty and safe)",
    )
    p.add_argument(
        "--selector", metavar="RULES.yaml",
        help="drive by a rules file (or a behaviour's name) instead, coloured by the behaviour in charge (with --behaviour: beside them)",
    )
    p.add_argument("-o", "--output", metavar="OUT.gif|OUT.mp4", help="file to write (default: RUN_DIR/animation.gif)")
    p.add_argument("--fps", type=_positive_float, help="playback frames per second (default: 1/dt, simulated time)")
    p.add_argument("--force", action="store_true", help="overwrite the output if it exists")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=_cmd_animate)

    p = sub.add_parser(
        "pareto",
        help="the behaviours, weighted mixtures and rule selectors in (time, energy, danger exposure)",
        description="Greedy rollouts of every run's pure behaviours, the controller alone, a simplex grid of weight "
        "vectors and any rules files, on the objectives' own metrics; the non-dominated set and its hypervolume per "
        "seed (exact, moocore) against one reference point for the call (1.1 x the worst reached value per metric). "
        "Peers' points (--peer, from pmrobot envelope) join the same figure and reference.",
    )
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR", help="folders made by pmrobot train (e.g. one per seed)")
    p.add_argument("--weights-grid", type=_positive_int, default=4, metavar="N", help="simplex divisions per axis (default 4: 15 vectors, 12 besides the pure behaviours)")
    p.add_argument("--rules", action="append", metavar="RULES.yaml", help="a rules selector to add (repeat for several)")
    p.add_argument("--peer", action="append", metavar="POINTS.json", help="another method's points (repeat for several)")
    p.add_argument("-o", "--output", metavar="FILE.png", help="also draw the points and fronts")
    p.add_argument("--force", action="store_true", help="overwrite FILE.png if it exists")
    p.add_argument("--json", action="store_true", help="print JSON (every point, front and hypervolume) instead of tables")
    p.set_defaults(run=_cmd_pareto)

    p = sub.add_parser(
        "envelope",
        help="train MORL-Baselines' Envelope Q-learning as a peer (the morl extra)",
        description="Train Envelope Q-learning (Yang et al. 2019, MORL-Baselines) on the same environment, torque grid, "
        "observations and rewards as the vector Q-net, for --steps N environment steps per seed or as many as each "
        "given run's trials took (--steps-of), then write its greedy points on a simplex grid of weights as JSON for "
        "pmrobot pareto --peer.",
    )
    p.add_argument("world", metavar="WORLD", help="a world file, or a shipped world's name (see pmrobot worlds)")
    p.add_argument("--config", metavar="train/X.yaml", help="the environment and rewards to use (default: the built-in defaults)")
    p.add_argument("--steps", type=_positive_int, help="environment steps per seed")
    p.add_argument("--steps-of", nargs="+", metavar="RUN_DIR", help="one seed per run folder, with that run's seed and its trials' environment steps")
    p.add_argument("--seeds", type=_parse_seeds, metavar="0-4", help="with --steps: the seeds (default: the config's)")
    p.add_argument("--weights-grid", type=_positive_int, default=4, metavar="N", help="simplex divisions per axis for the greedy points (default 4)")
    p.add_argument("-o", "--output", required=True, metavar="POINTS.json", help="file to write")
    p.add_argument("--force", action="store_true", help="overwrite POINTS.json if it exists")
    p.set_defaults(run=_cmd_envelope)

    p = sub.add_parser(
        "compare",
        help="tables over several runs (seeds, ablation)",
        description="Group runs by recipe and cross-criticism; print Markdown tables of the metrics "
        "(mean ± std), the orderings held per seed, and the trials each behaviour takes to reach a threshold "
        "(80 % of the way from the controller's return to the final level).",
    )
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR", help="folders made by pmrobot train")
    p.add_argument("--json", action="store_true", help="print JSON instead of Markdown")
    p.add_argument("--plot", metavar="FILE.png", help="also draw the mean learning curves of each group")
    p.add_argument("--force", action="store_true", help="overwrite the --plot file if it exists")
    p.set_defaults(run=_cmd_compare)

    p = sub.add_parser(
        "sweep",
        help="run a sweep of training runs (worlds x configs x overrides x seeds)",
        description="Run every cell of a sweep file (see README, 'Sweeps') into its own run folder under the sweep "
        "folder, then evaluate it. Complete cells are skipped and interrupted ones resume, so running the same "
        "command again finishes a stopped sweep; a failed cell is reported and the others go on (exit 1).",
    )
    p.add_argument("sweep", metavar="SWEEP.yaml", help="sweep file")
    p.add_argument("--backend", choices=("local", "ray"), default="local", help="local: a process pool on this machine (default); ray: Ray tasks")
    p.add_argument("--address", metavar="ADDR", help="Ray cluster to join (e.g. 10.0.0.1:6379, or 'auto'); default: a local Ray instance")
    p.add_argument("--workers", type=_positive_int, help="local processes (default: the number of cores)")
    p.add_argument("--out", metavar="DIR", help="sweep folder (default: runs/<name>)")
    p.add_argument("--list", action="store_true", help="list the cells and how far each has got; run nothing")
    p.set_defaults(run=_cmd_sweep)

    p = sub.add_parser(
        "report",
        help="aggregate a sweep: learning curves with 95%% bands, orderings per seed, the ablation table",
        description="Aggregate a sweep folder's complete cells per arm: report.md (ablation table, metrics, "
        "orderings per seed, trials to threshold), curves-<family>.png and thresholds-<family>.png, written "
        "into the sweep folder (regenerated each time).",
    )
    p.add_argument("sweep_dir", metavar="SWEEP_DIR", help="a folder made by pmrobot sweep")
    p.set_defaults(run=_cmd_report)

    p = sub.add_parser(
        "bench",
        help="measure step rates, pymunk to training",
        description="Measure, in one run on one core, the bare pymunk step rate of the world's space, environment "
        "steps/s under the potential field, training steps/s of one seed and of --seeds seeds side by side, the "
        "time of a trial and the projected time of a full run, with the ratios between them (medians of repeats).",
    )
    p.add_argument("--world", default="paper", metavar="WORLD", help="a world file, or a shipped world's name (see pmrobot worlds) (default: paper)")
    p.add_argument("--config", metavar="train/X.yaml", help="training configuration (default: train/paper.yaml's)")
    p.add_argument("--repeats", type=_positive_int, default=5, help="repeats of each measurement (default 5)")
    p.add_argument("--seeds", type=_positive_int, default=8, help="seeds trained side by side for the many-seeds rate (default 8)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=_cmd_bench)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    from pmrobot.learn.runfolder import RunFileError, RunFolderBusy, TrainingRefused

    try:
        args = build_parser().parse_args(argv)
        status = args.run(args)
        sys.stdout.flush()  # here, so that a closed pipe is caught below and not at exit
        return status
    except BrokenPipeError:  # the reader went away (| head): stop quietly, as other tools do
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except (UsageError, OutputExists, TrainingRefused, RunFileError, RunFolderBusy) as exc:
        print(exc if isinstance(exc, UsageError) else f"pmrobot: {exc}", file=sys.stderr)
        return 1
    except FileProblems as exc:  # a bad world, config or sweep file: one line per problem
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("pmrobot: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
