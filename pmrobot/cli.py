"""The `pmrobot` command: thin wrappers that parse options and call the library."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from .files import OutputExists, check_writable
from .world import WorldError, load_world


class UsageError(Exception):
    """A bad option or argument; reported in one line, exit status 1."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse would exit with status 2 and a usage dump
        raise UsageError(f"{self.prog}: {message} (see {self.prog} --help)")


def _cmd_check_world(args) -> int:
    bad = 0
    for path in args.worlds:
        try:
            world = load_world(path)
        except WorldError as exc:
            bad += 1
            for problem in exc.problems:
                print(problem, file=sys.stderr)
            continue
        kinds = {k: len(world.of_kind(k)) for k in ("obstacle", "slippery", "danger")}
        (x0, y0), (x1, y1) = world.bounds
        print(
            f"{path}: ok: '{world.name}', {x1 - x0:g} x {y1 - y0:g} m, "
            f"{kinds['obstacle']} obstacle, {kinds['slippery']} slippery, {kinds['danger']} danger; "
            f"start {list(world.start_position)} -> target {list(world.target_position)}"
        )
    return 1 if bad else 0


def _cmd_show_world(args) -> int:
    from .plots import plot_world

    world = load_world(args.world)
    check_writable(args.output, args.force)
    plot_world(world, args.output)
    print(f"wrote {args.output}")
    return 0


def _cmd_schema(args) -> int:
    from .schema import world_schema

    print(json.dumps(world_schema(), indent=2))
    return 0


def _cmd_validate_dynamics(args) -> int:
    from .crosscheck import format_table, report, validate_dynamics

    world = load_world(args.world) if args.world else None
    if args.plot:
        check_writable(args.plot, args.force)
    results = validate_dynamics(world, dt=args.dt, substeps=args.substeps)
    summary = report(results)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(format_table(results))
    if args.plot:
        from .plots import plot_crosscheck

        plot_crosscheck(results, args.plot)
        if not args.json:
            print(f"wrote {args.plot}")
    return 0 if summary["passed"] else 1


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
    p.add_argument("worlds", nargs="+", metavar="WORLD", help="world YAML files")
    p.set_defaults(run=_cmd_check_world)

    p = sub.add_parser(
        "show-world", help="draw a world to a PNG", description="Draw a world: bounds, regions by kind, start pose, target."
    )
    p.add_argument("world", metavar="WORLD", help="world YAML file")
    p.add_argument("-o", "--output", required=True, metavar="FILE.png", help="image to write")
    p.add_argument("--force", action="store_true", help="overwrite FILE.png if it exists (default: refuse)")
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
    p.add_argument("--substeps", type=_positive_int, default=4, help="pymunk steps per control step (default 4)")
    p.set_defaults(run=_cmd_validate_dynamics)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        return args.run(args)
    except UsageError as exc:
        print(exc, file=sys.stderr)
        return 1
    except WorldError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return 1
    except OutputExists as exc:
        print(f"pmrobot: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("pmrobot: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
