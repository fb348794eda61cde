"""`pmrobot`: the parser assembled from each command's `register`, and `main`, which turns every
expected failure into one readable message and exit status 1 (never a traceback)."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from pmrobot.cli import analysis_commands, train_commands, world_commands
from pmrobot.cli.options import Parser, UsageError
from pmrobot.files.atomic import OutputExists
from pmrobot.files.yamlread import FileProblems


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="pmrobot", description="Multi-dimensional Q-learning for a differential-drive robot in pymunk.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser, metavar="COMMAND")
    for register in (*world_commands.COMMANDS, *train_commands.COMMANDS, *analysis_commands.COMMANDS):
        register(sub)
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
