"""The commands over many runs: `pareto`, `envelope`, `compare`, `sweep`, `report`, `bench`."""

from __future__ import annotations

import json
import signal
import sys
from pathlib import Path

from pmrobot.cli import options
from pmrobot.cli.options import UsageError
from pmrobot.files.atomic import check_writable
from pmrobot.world.worldfile import load_world


def run_pareto(args) -> int:
    from pmrobot.experiments.fronts.pareto import ParetoError, pareto
    from pmrobot.experiments.fronts.peers import PeerFileError
    from pmrobot.experiments.fronts.view import format_pareto, plot_pareto

    if args.output:
        check_writable(args.output, args.force)
    try:
        result = pareto(args.run_dirs, args.weights_grid, args.rules or [], args.peer or [])
    except (ParetoError, PeerFileError) as exc:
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


def register_pareto(sub) -> None:
    p = sub.add_parser(
        "pareto",
        help="the behaviours, weighted mixtures and rule selectors in (time, energy, danger exposure)",
        description="Greedy rollouts of every run's pure behaviours, the controller alone, a simplex grid of weight "
        "vectors and any rules files, on the objectives' own metrics; the non-dominated set and its hypervolume per "
        "seed (exact, moocore) against one reference point for the call (1.1 x the worst reached value per metric). "
        "Peers' points (--peer, from pmrobot envelope) join the same figure and reference.",
    )
    options.add_run_dir(p, many=True)
    options.add_weights_grid(p, "simplex divisions per axis (default 4: 15 vectors, 12 besides the pure behaviours)")
    p.add_argument("--rules", action="append", metavar="RULES.yaml", help="a rules selector to add (repeat for several)")
    p.add_argument("--peer", action="append", metavar="POINTS.json", help="another method's points (repeat for several)")
    p.add_argument("-o", "--output", metavar="FILE.png", help="also draw the points and fronts")
    options.add_force(p, "FILE.png")
    options.add_json(p, "print JSON (every point, front and hypervolume) instead of tables")
    p.set_defaults(run=run_pareto)


def run_envelope(args) -> int:
    from pmrobot.experiments.fronts.envelope import PeerError, envelope_peer, require_morl, steps_of
    from pmrobot.files.atomic import atomic_write_text

    check_writable(args.output, args.force)
    if bool(args.steps) == bool(args.steps_of):
        raise UsageError("pmrobot envelope: give --steps N or --steps-of RUN_DIR... (one of them)")
    try:
        require_morl()
    except PeerError as exc:
        raise UsageError(f"pmrobot envelope: {exc}") from None
    world = load_world(args.world)
    cfg = options.train_config(args)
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


def register_envelope(sub) -> None:
    p = sub.add_parser(
        "envelope",
        help="train MORL-Baselines' Envelope Q-learning as a peer (the morl extra)",
        description="Train Envelope Q-learning (Yang et al. 2019, MORL-Baselines) on the same environment, torque grid, "
        "observations and rewards as the vector Q-net, for --steps N environment steps per seed or as many as each "
        "given run's trials took (--steps-of), then write its greedy points on a simplex grid of weights as JSON for "
        "pmrobot pareto --peer.",
    )
    options.add_world(p)
    options.add_config(p, "the environment and rewards to use (default: the built-in defaults)")
    p.add_argument("--steps", type=options.int_in(1, 10_000_000, "Envelope trains at about 100 steps/s"), help="environment steps per seed")
    p.add_argument("--steps-of", nargs="+", metavar="RUN_DIR", help="one seed per run folder, with that run's seed and its trials' environment steps")
    p.add_argument("--seeds", type=options.seeds, metavar="0-4", help="with --steps: the seeds (default: the config's)")
    options.add_weights_grid(p, "simplex divisions per axis for the greedy points (default 4)")
    p.add_argument("-o", "--output", required=True, metavar="POINTS.json", help="file to write")
    options.add_force(p, "POINTS.json")
    p.set_defaults(run=run_envelope)


def run_compare(args) -> int:
    from pmrobot.experiments.campaigns.runstats import compare_runs, format_comparison, mean_curves

    groups = compare_runs(args.run_dirs)
    if args.by_steps:
        check_writable(args.by_steps, args.force)
        if len({r["world"] for rs in groups.values() for r in rs}) > 1:
            raise UsageError("pmrobot compare --by-steps: give runs of one world (each world has its own constants and optimum)")
    text = json.dumps(groups, indent=2) if args.json else format_comparison(groups)
    if args.by_steps and not args.json:
        from pmrobot.experiments.campaigns.by_steps import matched_table

        text += "\n\n### At equal environment steps\n\n" + "\n".join(matched_table(groups))
    print(text)
    if args.by_steps:
        from pmrobot.experiments.campaigns.by_steps import plot_step_curves

        plot_step_curves(groups, args.by_steps)
    if args.plot:
        from pmrobot.experiments.media.plots import plot_group_curves

        check_writable(args.plot, args.force)
        plot_group_curves(mean_curves(groups), args.plot)
    return 0


def register_compare(sub) -> None:
    p = sub.add_parser(
        "compare",
        help="tables over several runs (seeds, ablation)",
        description="Group runs by recipe and cross-criticism; print Markdown tables of the metrics "
        "(mean ± std), the orderings held per seed, and the trials each behaviour takes to reach a threshold "
        "(80 % of the way from the controller's return to the final level). Stock learners' runs (pmrobot peer) "
        "are groups of their own.",
    )
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR", help="folders made by pmrobot train or pmrobot peer")
    options.add_json(p, "print JSON instead of Markdown")
    p.add_argument("--plot", metavar="FILE.png", help="also draw the mean learning curves of each group")
    p.add_argument("--by-steps", metavar="FILE.png", help="runs of one world side by side at equal environment steps: each behaviour's "
                   "greedy route on its own objective against the steps its learner trained (the Q-net's: all three behaviours' "
                   "together), drawn into FILE.png, and a table at matched budgets (absolute figures, over the best constant, "
                   "share of the room to the optimum)")
    options.add_force(p, "the --plot and --by-steps files")
    p.set_defaults(run=run_compare)


def run_sweep_command(args) -> int:
    from pmrobot.experiments.campaigns.sweep import cell_state, run_sweep
    from pmrobot.experiments.campaigns.sweepfile import load_sweep

    sweep = load_sweep(args.sweep)
    out = Path(args.out) if args.out else Path("runs") / sweep.name
    if args.list:
        for cell in sweep.cells:
            print(f"{cell.name}: {cell_state(cell, out)}")
        return 0
    # Ctrl-C stops the sweep (the cells checkpoint), also when the command was started with SIGINT
    # ignored, as a shell does for a background job: `pmrobot train` handles it the same way.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        status = run_sweep(sweep, out, args.backend, args.address, args.workers, log=lambda m: print(m, file=sys.stderr, flush=True))
    except KeyboardInterrupt:
        print("\ninterrupted: finished cells are kept and running ones checkpointed; run the same command again to finish the rest", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGINT, previous)
    failed = [name for name, r in status.items() if r["status"] not in ("done", "skipped", "elsewhere")]
    counts = {s: sum(r["status"] == s for r in status.values()) for s in ("done", "skipped", "elsewhere", "failed", "interrupted")}
    print(
        f"{out}: {counts['done']} run, {counts['skipped']} already complete, {counts['failed']} failed"
        + (f", {counts['elsewhere']} running in another process" if counts["elsewhere"] else "")
        + (f", {counts['interrupted']} interrupted" if counts["interrupted"] else "")
    )
    for name in failed:
        print(f"  {name}: {status[name]['error']}", file=sys.stderr)
    return 1 if failed else 0


def register_sweep(sub) -> None:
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
    p.add_argument("--workers", type=options.int_in(1, 256), help="local processes (default: the number of cores)")
    p.add_argument("--out", metavar="DIR", help="sweep folder (default: runs/<name>)")
    p.add_argument("--list", action="store_true", help="list the cells and how far each has got; run nothing")
    p.set_defaults(run=run_sweep_command)


def run_report(args) -> int:
    from pmrobot.experiments.campaigns.report import ReportError, report

    try:
        out = report(args.sweep_dir)
    except ReportError as exc:
        raise UsageError(f"pmrobot report: {exc}") from None
    print(out)
    return 0


def register_report(sub) -> None:
    p = sub.add_parser(
        "report",
        help="aggregate a sweep: learning curves with 95%% bands, orderings per seed, the ablation table",
        description="Aggregate a sweep folder's complete cells per arm: report.md (ablation table, metrics, "
        "orderings per seed, trials to threshold), curves-<family>.png and thresholds-<family>.png, written "
        "into the sweep folder (regenerated each time).",
    )
    p.add_argument("sweep_dir", metavar="SWEEP_DIR", help="a folder made by pmrobot sweep")
    p.set_defaults(run=run_report)


def run_bench(args) -> int:
    from pmrobot.experiments.bench import bench, format_bench
    from pmrobot.files.atomic import atomic_write_text

    if args.out:
        check_writable(args.out, args.force)  # before minutes of measuring
        parent = Path(args.out).resolve().parent
        while not parent.exists():
            parent = parent.parent
        if not parent.is_dir():
            raise UsageError(f"pmrobot bench: --out {args.out}: {parent} is a file, not a folder")
    cfg = options.train_config(args)
    if args.worlds:
        if not args.learners:
            raise UsageError("pmrobot bench --worlds: give --learners TRIALS, the trials to time across the worlds")
        from pmrobot.experiments.bench import format_set_split, set_split
        from pmrobot.world.worldset import world_set_paths

        worlds = [load_world(p) for p in world_set_paths(args.worlds)]
        result = set_split(worlds, cfg, args.learners)
        print(json.dumps(result, indent=2) if args.json else format_set_split(result))
        if args.out:
            atomic_write_text(args.out, json.dumps(result, indent=2) + "\n")
            print(f"wrote {args.out}", file=sys.stderr)
        return 0
    world = load_world(args.world)
    if args.learners:
        from pmrobot.experiments.bench import compare_learners, format_learners

        result = compare_learners(world, cfg, args.learners, rounds=args.repeats, robots=args.robots)
        text = format_learners(result)
    else:
        result = bench(world, cfg, repeats=args.repeats, seeds=args.seeds)
        text = format_bench(result)
    print(json.dumps(result, indent=2) if args.json else text)
    if args.out:
        atomic_write_text(args.out, json.dumps(result, indent=2) + "\n")
        print(f"wrote {args.out}", file=sys.stderr)
    return 0


def register_bench(sub) -> None:
    p = sub.add_parser(
        "bench",
        help="measure step rates, pymunk to training",
        description="Measure, in one run on one core, the bare pymunk step rate of the world's space, environment "
        "steps/s under the potential field, training steps/s of one seed and of --seeds seeds side by side, the "
        "time of a trial and the projected time of a full run, with the ratios between them (medians of repeats).",
    )
    options.add_world(p, option=True, default="paper")
    options.add_config(p, "training configuration (default: train/paper.yaml's)")
    p.add_argument("--repeats", type=options.int_in(1, 100), default=5, help="repeats of each measurement (default 5)")
    p.add_argument("--seeds", type=options.int_in(1, 256), default=8, help="seeds trained side by side for the many-seeds rate (default 8)")
    p.add_argument(
        "--learners", type=options.int_in(1, 100_000), default=0, metavar="TRIALS",
        help="instead: that many trials of training with the online and the fitted learner (fit_targets store and drawn) on the "
        "config, in alternation (--repeats rounds), each split into environment, acting and refits, and their ratio of wall time; "
        "then a refit's seconds at 10,000 and 100,000 transitions and the store's capacity, the wall time of 1,000, 4,000 and 10,000 "
        "trials projected from the measured run, and robots side by side (--robots)",
    )
    p.add_argument("--robots", type=options.counts, metavar="1,2,4", help="--learners: the robot counts side by side (default 1, 2, 4 and the machine's cores)")
    p.add_argument("--worlds", nargs="+", metavar="WORLD", help="with --learners: instead, where the time of a run across these worlds (files, "
                   "folders, set files) goes: every world's fields, then the trials split into environment, refits and acting, and the memory")
    p.add_argument("--out", metavar="FILE.json", help="also write the result as JSON to FILE (refused if it exists, unless --force)")
    p.add_argument("--force", action="store_true", help="overwrite --out")
    options.add_json(p, "print one JSON object")
    p.set_defaults(run=run_bench)


COMMANDS = (register_pareto, register_envelope, register_compare, register_sweep, register_report, register_bench)
