"""The commands on worlds and dynamics: `worlds`, `check-world`, `show-world`, `schema`,
`validate-dynamics`. Each command is a `register(sub)` that adds its parser and a `run(args)`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from pmrobot.cli import options
from pmrobot.cli.options import UsageError
from pmrobot.files.atomic import check_writable
from pmrobot.learn.config import MAX_DT, MAX_SUBSTEPS, MIN_DT
from pmrobot.world.worldfile import WorldError, load_world


def run_worlds(args) -> int:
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


def register_worlds(sub) -> None:
    p = sub.add_parser(
        "worlds",
        help="list the shipped worlds",
        description="List the worlds installed with pmrobot, one line each: name, size, regions, description. "
        "Any command that takes a WORLD takes one of these names as well as a path.",
    )
    p.add_argument("--paths", action="store_true", help="also print where each file is")
    p.set_defaults(run=run_worlds)


def run_check_world(args) -> int:
    from pmrobot.env.fields import NoRoute
    from pmrobot.env.settings import EnvConfig, world_fields

    bad = 0
    for path in args.worlds:
        try:
            world = load_world(path)
            fields = world_fields(EnvConfig(), world)
            if world.tasks is not None:
                from pmrobot.env.tasks import task_set

                task_set(world)  # room in every start area, every target reachable from each
        except (WorldError, NoRoute) as exc:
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
            f"route {fields.value('distance', world.start_position):.1f} m" + _tasks_summary(world)
        )
    return 1 if bad else 0


def _tasks_summary(world) -> str:
    tasks = world.tasks
    if tasks is None:
        return ""
    held_starts = sum(s.held_out for s in tasks.starts)
    held_targets = sum(t.held_out for t in tasks.targets)
    return (f"; tasks: {len(tasks.starts)} start areas ({held_starts} held out), {len(tasks.targets)} targets ({held_targets} held out), "
            f"{len(tasks.held_out_combinations())} held-out combinations")


def register_check_world(sub) -> None:
    p = sub.add_parser(
        "check-world",
        help="validate world files",
        description="Validate world files: a summary line per good file, every problem of a bad one. Exit 1 if any is bad.",
    )
    p.add_argument("worlds", nargs="+", metavar="WORLD", help="world files or shipped worlds' names (see pmrobot worlds)")
    p.set_defaults(run=run_check_world)


def run_generate_worlds(args) -> int:
    from pmrobot.cli.progress import print_bar
    from pmrobot.env.generated import GenerationFailed, generate_worlds
    from pmrobot.files.atomic import atomic_write_text
    from pmrobot.world.generator import GeneratorError, GeneratorSettings, load_generator_settings, world_name

    try:
        settings = load_generator_settings(args.settings) if args.settings else GeneratorSettings()
    except GeneratorError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return 1
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"pmrobot generate-worlds: -o {out} is a file; give a folder (it is made if missing)")
    names = [out / f"{world_name(args.seed, i)}.yaml" for i in range(args.count)]
    if not args.force:
        taken = [p for p in names if p.exists()]
        if taken:
            raise UsageError(f"pmrobot generate-worlds: {len(taken)} of the files exist already (the first: {taken[0]}); "
                             "pass --force to overwrite them, or choose another -o or --seed")
    tty = sys.stderr.isatty()
    show = None if args.quiet else (lambda done, total: (tty or done == total) and print_bar(done, total, f"world {done}/{total}", tty))
    try:
        worlds = generate_worlds(settings, args.count, args.seed, show)
    except GenerationFailed as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return 1
    try:
        for path, world in zip(names, worlds):
            atomic_write_text(path, world.text)
    except OSError as exc:
        raise UsageError(f"pmrobot generate-worlds: cannot write into {out}: {exc.strerror or exc}") from None
    redraws = sum(w.redraws for w in worlds)
    print(f"wrote {len(worlds)} world{'s' if len(worlds) != 1 else ''} to {out} (generator seed {args.seed}; "
          f"{redraws} draw{'s' if redraws != 1 else ''} failed the checks and {'were' if redraws != 1 else 'was'} drawn again)")
    return 0


def register_generate_worlds(sub) -> None:
    from pmrobot.world.generator import MAX_COUNT

    p = sub.add_parser(
        "generate-worlds",
        help="write random world files that pass check-world",
        description="Write COUNT world files gen-SEED-NNNN.yaml into DIR: random rooms with obstacles, slippery ground and danger "
        "(one danger region across the straight line), a start, a target and a tasks section. Each passes check-world (a draw "
        "that does not is drawn again, and the redraws are counted); the same seed writes the same files, byte for byte.",
    )
    p.add_argument("--count", type=options.int_in(1, MAX_COUNT), required=True, metavar="N", help="worlds to write")
    p.add_argument("--seed", type=options.int_in(0, 2**31 - 1), default=0, metavar="S", help="the generator's seed (default 0)")
    p.add_argument("-o", "--out", required=True, metavar="DIR", help="folder to write them into (made if missing)")
    p.add_argument("--settings", metavar="GEN.yaml", help="the generator's knobs (default: the shipped ones, docs/worlds.md)")
    p.add_argument("--force", action="store_true", help="overwrite files of the same names")
    options.add_quiet(p)
    p.set_defaults(run=run_generate_worlds)


def run_show_world(args) -> int:
    from pmrobot.env.drawing import plot_field, plot_world

    world = load_world(args.world)
    check_writable(args.output, args.force)
    if args.field:
        from pmrobot.env.fields import OBJECTIVE_FIELDS
        from pmrobot.env.settings import world_fields

        env_cfg = options.train_config(args).env
        plot_field(world, world_fields(env_cfg, world), OBJECTIVE_FIELDS.get(args.field, args.field), args.output, args.field)
    else:
        plot_world(world, args.output)
    print(f"wrote {args.output}")
    return 0


def register_show_world(sub) -> None:
    p = sub.add_parser(
        "show-world", help="draw a world to a PNG", description="Draw a world: bounds, regions by kind, start pose, target."
    )
    options.add_world(p)
    p.add_argument("-o", "--output", required=True, metavar="FILE.png", help="image to write")
    options.add_force(p, "FILE.png")
    p.add_argument(
        "--field",
        choices=("energy", "hasty", "safe", "distance"),
        help="draw an objective's cost-to-go field with its streamlines instead (distance: the navigation controller's)",
    )
    options.add_config(p, "the training config whose field settings to use (default: the defaults)")
    p.set_defaults(run=run_show_world)


def run_schema(args) -> int:
    from pmrobot.world.schema import world_schema

    print(json.dumps(world_schema(), indent=2))
    return 0


def register_schema(sub) -> None:
    p = sub.add_parser(
        "schema", help="print the JSON Schema of world files", description="Print the JSON Schema of world files, for editors."
    )
    p.set_defaults(run=run_schema)


def run_validate_dynamics(args) -> int:
    from pmrobot.physics.crosscheck import format_table, report, validate_dynamics

    world = load_world(args.world) if args.world else None
    if args.plot:
        check_writable(args.plot, args.force)
    results = validate_dynamics(world, dt=args.dt, substeps=args.substeps, adaptive=not args.fixed_substeps)
    summary = report(results)
    print(json.dumps(summary, indent=2) if args.json else format_table(results))
    if args.plot:
        from pmrobot.experiments.media.plots import plot_crosscheck

        plot_crosscheck(results, args.plot)
        if not args.json:
            print(f"wrote {args.plot}")
    return 0 if summary["passed"] else 1


def register_validate_dynamics(sub) -> None:
    p = sub.add_parser(
        "validate-dynamics",
        help="cross-check pymunk against the paper's state-space model",
        description="Drive the pymunk robot and the paper's state-space model with the same torques and "
        "compare. Exit 1 if any scenario exceeds its tolerance.",
    )
    options.add_world(p, option=True, extra=" whose robot parameters and terrain to take (default: the paper's robot)")
    options.add_json(p)
    p.add_argument("--plot", metavar="FILE.png", help="also draw both trajectories of every scenario")
    options.add_force(p, "the --plot file")
    p.add_argument("--dt", type=options.float_in(MIN_DT, MAX_DT, "the steps of 20 s of driving"), default=0.1, help="control step [s] (default 0.1, the trainer's)")
    p.add_argument("--substeps", type=options.int_in(1, MAX_SUBSTEPS), default=4, help="pymunk steps per control step near solids (default 4)")
    p.add_argument("--fixed-substeps", action="store_true", help="always --substeps pymunk steps, also far from solids")
    p.set_defaults(run=run_validate_dynamics)


def run_optimum(args) -> int:
    from pmrobot.experiments.optimum.solve import NoPlan, OptimumUnavailable, format_optimum, optimum

    world = load_world(args.world)
    for out in (args.output, args.plot):
        if out:
            check_writable(out, args.force)
    objectives = tuple(dict.fromkeys(args.objectives.split(",")))
    unknown = [o for o in objectives if o not in ("energy", "hasty", "safe")]
    if unknown:
        raise options.UsageError(f"pmrobot optimum: unknown objective {unknown[0]!r} (use energy, hasty, safe, comma-separated)")
    try:
        result = optimum(world, options.train_config(args).env, objectives=objectives)
    except (OptimumUnavailable, NoPlan) as exc:
        print(f"pmrobot: {exc}", file=sys.stderr)
        return 1
    if args.plot:
        from pmrobot.experiments.media.plots import plot_optimum
        from pmrobot.experiments.optimum.solve import replay_path

        env_cfg = options.train_config(args).env
        paths = {o: replay_path(world, env_cfg, result[o]["torques"])[1] for o in objectives if o in result}
        plot_optimum(world, result, paths, args.plot)
    text = json.dumps(result, indent=1)
    if args.output:
        from pmrobot.files.atomic import atomic_write_text

        atomic_write_text(args.output, text + "\n")
    if args.json:
        print(text)
    else:
        print(format_optimum(result))
        for out in (args.output, args.plot):
            if out:
                print(f"wrote {out}")
    return 0 if all(result[o]["replay_agrees"] for o in objectives if o in result) else 1


def register_optimum(sub) -> None:
    p = sub.add_parser(
        "optimum",
        help="the reference optimum of a world: least energy, least time, farthest from danger",
        description="Trajectory optimisation on the exact model (CasADi and IPOPT: pip install 'pmrobot[optimum]'): "
        "for each objective the best the robot can do in the torque box the behaviours reach (the controller's "
        "forward torque plus the Q-net's bound), driven open loop in pymunk. A world takes one to a few minutes. "
        "Exit 1 if a replay does not reproduce its plan (arrival without contact, time and energy within 2 %).",
    )
    options.add_world(p)
    options.add_config(p, "the training config whose robot step, time limit and torque box to use (default: the defaults)")
    p.add_argument("--objectives", default="energy,hasty,safe", metavar="LIST", help="which optima (default energy,hasty,safe)")
    p.add_argument("-o", "--output", metavar="FILE.json", help="also write the result, torques included (for evaluate --optimum)")
    p.add_argument("--plot", metavar="FILE.png", help="also draw each objective's plan, as pymunk drove it, on the world")
    options.add_force(p, "FILE.json and FILE.png")
    options.add_json(p)
    p.set_defaults(run=run_optimum)


COMMANDS = (register_check_world, register_generate_worlds, register_worlds, register_show_world, register_schema, register_validate_dynamics, register_optimum)
