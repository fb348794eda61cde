"""The `pmrobot` command, the top layer: thin commands that parse options and call the library.
`options` holds what commands share, `progress` the progress bars, and each `*_commands` module a
`register(sub)` and a `run(args)` per command."""

from pmrobot.cli.main import build_parser, main

__all__ = ["build_parser", "main"]
