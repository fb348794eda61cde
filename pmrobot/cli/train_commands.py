"""The commands that train and look at one run: `train`, `evaluate`, `animate`."""

from __future__ import annotations

import dataclasses
import json
import signal
import sys
from pathlib import Path

from pmrobot.cli import options
from pmrobot.cli.options import UsageError
from pmrobot.cli.progress import frame_progress, trial_progress
from pmrobot.files.atomic import check_writable
from pmrobot.learn.config import MAX_TRIALS
from pmrobot.world.worldfile import load_world


def _runs_to_resume(args) -> tuple[list, list[Path]]:
    from pmrobot.learn.config import load_config

    if args.world or args.config or args.seed is not None or args.seeds or args.out or args.no_cross_criticism or args.tasks:
        raise UsageError("pmrobot train: --resume DIR continues a run as it was configured; give only --trials with it")
    run_dirs = [Path(d) for d in args.resume]
    cfgs = [load_config(d / "config.yaml") for d in run_dirs]
    if args.trials is not None:
        cfgs = [dataclasses.replace(cfg, trials=args.trials) for cfg in cfgs]
    return cfgs, run_dirs


def _new_runs(args) -> tuple[list, list[Path]]:
    if not args.world:
        raise UsageError("pmrobot train: give a WORLD file (or --resume DIR)")
    if args.seed is not None and args.seeds:
        raise UsageError("pmrobot train: give --seed or --seeds, not both")
    from pmrobot.world.worldset import world_set_paths

    paths = world_set_paths(args.world)
    worlds = [load_world(p) for p in paths]  # every file checked before anything is trained
    world = worlds[0]
    args.world = paths
    cfg = options.train_config(args)
    if args.trials is not None:
        cfg = dataclasses.replace(cfg, trials=args.trials)
    if args.no_cross_criticism:
        cfg = dataclasses.replace(cfg, learner=dataclasses.replace(cfg.learner, cross_criticism=False))
    if args.tasks:
        for world_, path in zip(worlds, paths):
            if world_.tasks is None:
                raise UsageError(f"pmrobot train --tasks: the world '{world_.name}' ({path}) has no tasks section (docs/tasks.md)")
        cfg = dataclasses.replace(cfg, env=dataclasses.replace(cfg.env, tasks=True))
    from pmrobot.learn.training import default_run_dir

    seeds = args.seeds or (cfg.seed if args.seed is None else args.seed,)
    cfgs = [dataclasses.replace(cfg, seed=seed) for seed in seeds]
    if args.seeds:  # one run folder per seed, under --out if given
        run_dirs = [Path(args.out) / f"seed{c.seed}" if args.out else default_run_dir(world, c, worlds=len(worlds)) for c in cfgs]
    else:
        run_dirs = [Path(args.out) if args.out else default_run_dir(world, cfgs[0], worlds=len(worlds))]
    return cfgs, run_dirs


def run_train(args) -> int:
    # Ctrl-C works from the first moment, also when the command was started with SIGINT ignored (as a
    # shell starts a background job); training installs its own handlers once it runs.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    cfgs, run_dirs = _runs_to_resume(args) if args.resume else _new_runs(args)  # bad input is refused before torch loads
    from pmrobot.learn.livelog import LiveLogError
    from pmrobot.learn.training import train_seeds

    world_path = None if args.resume else args.world
    cfg = cfgs[0]
    seeds_text = ", ".join(str(c.seed) for c in cfgs)
    where = run_dirs[0] if len(run_dirs) == 1 else f"{len(run_dirs)} run folders: " + " ".join(map(str, run_dirs))
    across = f" across {len(world_path)} worlds" if world_path is not None and len(world_path) > 1 else ""
    print(f"training {cfg.trials} trials{across}, recipe {cfg.recipe}, seed{'s' if len(cfgs) > 1 else ''} {seeds_text}, cross-criticism {'on' if cfg.learner.cross_criticism else 'off'}{', a task per trial' if cfg.env.tasks else ''}{f', {args.envs} robots side by side' if args.envs > 1 else ''} -> {where}", file=sys.stderr)
    try:
        train_seeds(
            world_path, cfgs, run_dirs, resume=bool(args.resume), progress=None if args.quiet else trial_progress(args.envs),
            tensorboard=args.tensorboard, robots=args.envs,
        )
    except LiveLogError as exc:
        raise UsageError(f"pmrobot train: {exc}") from None
    except KeyboardInterrupt as exc:  # Interrupted (at a trial's end), StopNow (mid-trial), or a Ctrl-C before training began
        again = " ".join(str(d) for d in run_dirs if (d / "checkpoint.pt").exists() and not (d / "model.pt").exists())
        if all((d / "model.pt").exists() for d in run_dirs):
            print(f"\ninterrupted as the last trial ended: training is complete (next: pmrobot evaluate {run_dirs[0]})", file=sys.stderr)
        elif not again:
            print("\ninterrupted before any trial had finished: nothing was kept", file=sys.stderr)
        else:
            kept = "the last checkpoint stands" if getattr(exc, "now", False) else "every finished trial is checkpointed"
            print(f"\ninterrupted: {kept}; continue with: pmrobot train --resume {again}", file=sys.stderr)
        return 128 + getattr(exc, "signum", signal.SIGINT)
    for run_dir in run_dirs:
        print(f"done: {run_dir}  (next: pmrobot evaluate {run_dir})")
    return 0


def register_train(sub) -> None:
    p = sub.add_parser(
        "train",
        help="train the vector Q-net on a world",
        description="Train the vector Q-net with cross-criticism (the dynamics cross-check runs first; "
        "training refuses to start if it fails). Writes a run folder: config.yaml, world.yaml, "
        "metrics.csv, evals.csv, checkpoint.pt, model.pt. Ctrl-C stops at the end of the running trial, "
        "checkpointed; --resume continues it.",
    )
    p.add_argument("world", nargs="*", metavar="WORLD", help=options.WORLD_HELP + "; several, a folder of them or a world-set file "
                   "train one policy across them, a world per trial (docs/worlds.md; not with --resume)")
    options.add_config(p)
    p.add_argument("--trials", type=options.int_in(1, MAX_TRIALS, "a trial takes about 0.06 s on the paper world"), help="number of trials (default: the config's, 1000)")
    p.add_argument("--seed", type=int, help="random seed (default: the config's, 0)")
    p.add_argument(
        "--seeds", type=options.seeds, metavar="0-7",
        help="train these seeds side by side in one process, each into its own run folder (under --out DIR as DIR/seed<S>), as if trained alone",
    )
    p.add_argument("--out", metavar="DIR", help="run folder to create (default: runs/<world>-<recipe>-seed<S>, never an existing one)")
    p.add_argument("--resume", metavar="DIR", nargs="+", help="continue the run(s) in DIR from the last checkpoint (--trials extends them); several DIRs of one world and config train side by side")
    p.add_argument("--no-cross-criticism", action="store_true", help="ablation: component k learns only in behaviour k's trials")
    p.add_argument("--tasks", action="store_true", help="draw a training task (start, target) every trial from the world's tasks "
                   "section (env.tasks: true); evaluate then runs the held-out tasks")
    p.add_argument(
        "--envs", type=options.int_in(1, 64), default=1, metavar="K",
        help="robots side by side: K worker processes collect the trials between two refits, each with its own robot (the fitted "
        "learner with learner.trial_streams: true; the same run whatever K; default 1, in this process)",
    )
    options.add_quiet(p)
    p.add_argument(
        "--tensorboard", metavar="DIR",
        help="also write live curves for TensorBoard under DIR/<run folder name> (the tensorboard extra); the CSVs stay the record",
    )
    p.set_defaults(run=run_train)


def peer_progress():
    """Progress of a stock learner on stderr: steps done, its last greedy route's own score, steps per second, time left."""
    from pmrobot.cli.progress import print_bar

    tty = sys.stderr.isatty()
    shown = {"at": -1}

    def show(done: int, total: int, last: dict | None, rate: float) -> None:
        tick = done * (100 if tty else 10) // total
        if tick == shown["at"] and done != total:
            return
        shown["at"] = tick
        said = ""
        if last is not None:
            said = (f" | greedy at {int(last['env_steps']):,}: {'arrives' if int(last['reached']) else 'does not arrive'}, {float(last['time_s']):.1f} s, "
                    f"energy {float(last['energy']):.4f}, {float(last['min_danger_distance_m']):.2f} m from danger")
        print_bar(done, total, f"{done:,}/{total:,} steps{said} | {rate:.0f}/s, {(total - done) / max(rate, 1e-9):.0f} s left", tty)

    return show


def run_peer(args) -> int:
    signal.signal(signal.SIGINT, signal.default_int_handler)
    from pmrobot.learn.config import PeerConfig

    world = load_world(args.world)  # bad input refused before torch loads
    cfg = options.train_config(args)
    peer = dataclasses.replace(cfg.peer if cfg.peer.algo != "none" else PeerConfig(), algo=args.algo, objective=args.objective)
    if args.steps is not None:
        peer = dataclasses.replace(peer, steps=args.steps)
    if args.eval_every is not None:
        peer = dataclasses.replace(peer, eval_every=args.eval_every)
    if peer.eval_every and peer.steps // peer.eval_every > 10_000:
        raise UsageError(f"pmrobot peer: --eval-every {peer.eval_every:,} would make {peer.steps // peer.eval_every:,} greedy rollouts; at most 10,000")
    cfg = dataclasses.replace(cfg, peer=peer, seed=cfg.seed if args.seed is None else args.seed)
    if cfg.env.tasks:
        raise UsageError("pmrobot peer: a peer trains on the world's own start and target; the config sets env.tasks: true")
    from pmrobot.learn.peer import PeerError, default_peer_dir, peer_name, require_sb3, train_peer

    try:
        require_sb3()
    except PeerError as exc:
        raise UsageError(f"pmrobot peer: {exc}") from None
    run_dir = Path(args.out) if args.out else default_peer_dir(world, cfg)
    print(f"training {peer_name(cfg)} (Stable-Baselines3) for {peer.steps:,} environment steps, recipe {cfg.recipe}, seed {cfg.seed} -> {run_dir}",
          file=sys.stderr)
    try:
        train_peer(args.world, cfg, run_dir, progress=None if args.quiet else peer_progress())
    except KeyboardInterrupt:
        print(f"\ninterrupted: no model.pt was written; the greedy curve so far is in {run_dir / 'evals.csv'}", file=sys.stderr)
        return 130
    print(f"done: {run_dir}  (next: pmrobot evaluate {run_dir})")
    return 0


def register_peer(sub) -> None:
    from pmrobot.learn.config import MAX_PEER_STEPS

    p = sub.add_parser(
        "peer",
        help="train a stock learner (Stable-Baselines3's PPO or DQN) on one objective, beside the vector Q-net",
        description="Train Stable-Baselines3's PPO or DQN at its defaults on the recipe's own environment, over the Q-net's torque grid, "
        "on one objective's reward alone (the ecosystem extra). The dynamics cross-check runs first. Writes a run folder that "
        "evaluate, compare, report and sweep read as they read ours: config.yaml (with a peer section), world.yaml, physics.json, "
        "metrics.csv (every training episode), evals.csv (a greedy route every --eval-every steps), model.pt (the policy's "
        "weights as tensors, read weights-only).",
    )
    options.add_world(p)
    p.add_argument("--algo", required=True, choices=("ppo", "dqn"), help="the stock learner")
    p.add_argument("--objective", required=True, choices=("energy", "hasty", "safe"), help="the one objective whose reward it learns")
    p.add_argument("--steps", type=options.int_in(1, MAX_PEER_STEPS, "200,000 take about 2 minutes of PPO on one core"),
                   help="environment steps of training (default: the config's peer.steps, 200,000)")
    p.add_argument("--eval-every", type=options.int_in(0, MAX_PEER_STEPS), metavar="N",
                   help="a greedy route after every N environment steps, the learning curve (default: the config's peer.eval_every, 10,000; 0: only at the end)")
    options.add_config(p, "the recipe whose environment, controller, rewards and torque grid the peer uses (default: the built-in defaults); "
                       "its peer section, if any, gives the peer's settings")
    p.add_argument("--seed", type=int, help="random seed (default: the config's, 0)")
    p.add_argument("--out", metavar="DIR", help="run folder to create (default: runs/<world>-<algo>-<objective>-seed<S>, never an existing one)")
    options.add_quiet(p)
    p.set_defaults(run=run_peer)


def _pairs_done(k: int, n: int) -> None:
    print(f"\rheld-out pairs: {k}/{n}", end="\n" if k == n else "", file=sys.stderr, flush=True)


def _worlds_done(k: int, n: int) -> None:
    print(f"\rworlds: {k}/{n}", end="\n" if k == n else "", file=sys.stderr, flush=True)


def _evaluate_worlds(args) -> int:
    if args.world or args.tasks or args.selector or args.weights or args.optimum or args.task_optimum:
        raise UsageError("pmrobot evaluate --worlds: runs each world's own start and target against its shipped optimum, if any; "
                         "give it without --world, --tasks, --selector, --weights, --optimum and --task-optimum")
    from pmrobot.experiments.evaluation.worlds import evaluate_worlds, format_worlds

    result = evaluate_worlds(args.run_dir, args.worlds, figures=not args.no_figures, progress=None if args.json else _worlds_done)
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(format_worlds(result))
    label = result["label"]
    print(f"\nthe read-out in {Path(args.run_dir) / f'evaluation-worlds-{label}.json'}"
          + ("" if args.no_figures else f"; every world's routes in {Path(args.run_dir) / f'worlds-{label}.png'}"))
    return 0


def run_evaluate(args) -> int:
    from pmrobot.experiments.evaluation.run import evaluate_run, format_evaluation

    if args.worlds:
        return _evaluate_worlds(args)
    if args.selector and args.weights:
        raise UsageError("pmrobot evaluate: give --selector or --weights, not both")
    from pmrobot.experiments.optimum.gaps import OptimumFileError

    try:
        result = evaluate_run(args.run_dir, figures=not args.no_figures, selector=args.selector or args.weights, optimum=args.optimum,
                              tasks=args.tasks, task_seed=args.task_seed, world=args.world, task_optimum=args.task_optimum,
                              progress=None if args.json else _pairs_done)
    except OptimumFileError as exc:
        print(f"pmrobot: {exc}", file=sys.stderr)
        return 1
    except Exception as exc:  # the per-pair optimum's own failures (no CasADi, no plan): one line, exit 1
        from pmrobot.experiments.optimum.solve import NoPlan, OptimumUnavailable

        if not isinstance(exc, (OptimumUnavailable, NoPlan)):
            raise
        print(f"pmrobot evaluate --task-optimum: {exc}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(format_evaluation(result))
        if not args.no_figures:
            suffix = f"-{result['world']}" if args.world else ""
            names = [f"trajectories{suffix}.png", f"torques{suffix}.png", *([] if suffix else ["learning_curves.png"]),
                     *([f"task-routes{suffix}.png"] if result.get("tasks") else [])]
            print(f"\nfigures in {args.run_dir}: {', '.join(names)}" + (f"; the read-out in evaluation{suffix}.json" if suffix else ""))
    return 0


def register_evaluate(sub) -> None:
    p = sub.add_parser(
        "evaluate",
        help="greedy rollouts of a trained run, with figures",
        description="Greedy rollouts of each behaviour and of the potential-field controller alone; "
        "writes evaluation.json, trajectories.png, torques.png and learning_curves.png into RUN_DIR.",
    )
    options.add_run_dir(p)
    options.add_json(p)
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    p.add_argument(
        "--selector", metavar="RULES.yaml",
        help="also drive one episode by a rules file (or a behaviour's name), reporting the time each behaviour was in charge",
    )
    p.add_argument(
        "--weights", type=options.weights, metavar="WE,WH,WS",
        help="also drive one episode by the argmax of the weighted, per-state normalised Q components (energy, hasty, safe)",
    )
    p.add_argument(
        "--optimum", metavar="FILE.json",
        help="the reference optimum to measure gaps against (pmrobot optimum -o); default: the one shipped for this world and torque box, if any",
    )
    p.add_argument(
        "--tasks", type=options.task_count, metavar="N",
        help="also run N held-out (start, target) pairs of the world's tasks section, each against its own best constant "
        "(default: 20 for a run trained with --tasks, else 0)",
    )
    p.add_argument("--task-seed", type=int, default=0, metavar="S", help="draws the held-out pairs' starts (default 0)")
    p.add_argument("--task-optimum", action="store_true", help="also solve each held-out pair's reference optimum (the optimum extra; "
                   "a minute or more a pair) and report every behaviour's gap to it")
    p.add_argument("--world", metavar="WORLD", help="evaluate on another world than the one trained on (a transfer test: "
                   "train with env.position_inputs: false), into evaluation-<world>.json beside the run's own")
    p.add_argument("--worlds", nargs="+", metavar="WORLD", help="evaluate on a set of worlds (files, folders of them, world-set files): "
                   "one row per world against its own best constants, controller alone and shipped optimum, then rates and margins over "
                   "the worlds the run never trained on; into evaluation-worlds-<name>.json and the small multiples worlds-<name>.png")
    p.set_defaults(run=run_evaluate)


def run_animate(args) -> int:
    from pmrobot.experiments.media.animation import AnimationError, animate, check_output

    out = args.output or str(Path(args.run_dir) / "animation.gif")
    check_writable(out, args.force)
    try:
        check_output(out)  # before the rollouts: a missing ffmpeg is said at once
        result = animate(args.run_dir, out, args.behaviour, args.fps, None if args.quiet else frame_progress(), args.selector)
    except AnimationError as exc:
        raise UsageError(f"pmrobot animate: {exc}") from None
    print(f"{result['path']}: {result['frames']} frames at {result['fps']:g} frames/s ({', '.join(result['behaviours'])})")
    return 0


def register_animate(sub) -> None:
    p = sub.add_parser(
        "animate",
        help="a GIF or MP4 of the learned behaviours driving",
        description="Greedy rollouts of the learned behaviours (default: all three, side by side) from start to "
        "target, with their wheel torques traced below, one frame per control step. GIF through Pillow; MP4 "
        "needs ffmpeg (on PATH, or from the video extra).",
    )
    options.add_run_dir(p)
    p.add_argument(
        "--behaviour", action="append", choices=("energy", "hasty", "safe", "potential_field"),
        help="a behaviour to show (repeat for several; default: energy, hasty and safe)",
    )
    p.add_argument(
        "--selector", metavar="RULES.yaml",
        help="drive by a rules file (or a behaviour's name) instead, coloured by the behaviour in charge (with --behaviour: beside them)",
    )
    p.add_argument("-o", "--output", metavar="OUT.gif|OUT.mp4", help="file to write (default: RUN_DIR/animation.gif)")
    p.add_argument("--fps", type=options.positive_float, help="playback frames per second (default: 1/dt, simulated time)")
    options.add_force(p, "the output")
    options.add_quiet(p)
    p.set_defaults(run=run_animate)


COMMANDS = (register_train, register_peer, register_evaluate, register_animate)
