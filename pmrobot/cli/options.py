"""What every command of `pmrobot` shares: the parser that reports a bad option in one line (exit 1,
no usage dump), the option types, and the option groups several commands take, each defined once."""

from __future__ import annotations

import argparse


class UsageError(Exception):
    """A bad option or argument; reported in one line, exit status 1."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse would exit with status 2 and a usage dump
        raise UsageError(f"{self.prog}: {message} (see {self.prog} --help)")


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
    return value


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {text}")
    return value


def int_in(low: int, high: int, why: str = ""):
    """An option type: a whole number in [low, high]; `why` says what the upper limit guards."""

    def parse(text: str) -> int:
        value = positive_int(text) if low >= 1 else int(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be in [{low:,}, {high:,}], got {text}" + (f" ({why})" if why else ""))
        return value

    return parse


def float_in(low: float, high: float, why: str = ""):
    """An option type: a number in [low, high]."""

    def parse(text: str) -> float:
        value = positive_float(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be in [{low:g}, {high:g}], got {text}" + (f" ({why})" if why else ""))
        return value

    return parse


def seeds(text: str) -> tuple[int, ...]:
    from pmrobot.learn.config import parse_seeds

    try:
        return parse_seeds(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def counts(text: str) -> tuple[int, ...]:
    """Robot counts such as 1,2,4: each 1 to 64."""
    try:
        values = tuple(sorted({int(x) for x in text.split(",")}))
    except ValueError:
        values = ()
    if not values or not all(1 <= v <= 64 for v in values):
        raise argparse.ArgumentTypeError(f"{text!r}: expected counts of robots from 1 to 64, such as 1,2,4")
    return values


def weights(text: str) -> tuple[float, float, float]:
    from pmrobot.learn.selection import Weights

    try:
        values = tuple(float(x) for x in text.split(","))
        Weights(values)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc}" if "weights" in str(exc) else f"{text!r}: expected three numbers such as 1,2,1") from None
    return values


WORLD_HELP = "a world file, or a shipped world's name (see pmrobot worlds)"


def add_world(p: argparse.ArgumentParser, *, option: bool = False, default: str | None = None, extra: str = "") -> None:
    """WORLD: a file or a shipped world's name; as `--world` with `option`."""
    text = WORLD_HELP + (f" (default: {default})" if default else "") + extra
    if option:
        p.add_argument("--world", default=default, metavar="WORLD", help=text)
    else:
        p.add_argument("world", metavar="WORLD", help=text)


def add_config(p: argparse.ArgumentParser, what: str = "training configuration (default: the built-in defaults, which are train/paper.yaml)") -> None:
    p.add_argument("--config", metavar="train/X.yaml", help=what)


def train_config(args):
    """The `--config` file's TrainConfig, or the defaults."""
    from pmrobot.learn.config import TrainConfig, load_config

    return load_config(args.config) if args.config else TrainConfig()


def add_json(p: argparse.ArgumentParser, what: str = "print one JSON object instead of the table") -> None:
    p.add_argument("--json", action="store_true", help=what)


def add_force(p: argparse.ArgumentParser, what: str) -> None:
    """--force: overwrite `what` if it exists (the default refuses: nothing a user made is lost)."""
    p.add_argument("--force", action="store_true", help=f"overwrite {what} if it exists (default: refuse)")


def add_quiet(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def add_run_dir(p: argparse.ArgumentParser, many: bool = False) -> None:
    if many:
        p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR", help="folders made by pmrobot train (e.g. one per seed)")
    else:
        p.add_argument("run_dir", metavar="RUN_DIR", help="a folder made by pmrobot train")


def add_weights_grid(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--weights-grid", type=int_in(1, 20, "a rollout per weight vector: 231 of them at 20"), default=4, metavar="N", help=what)


def task_count(text: str) -> int:
    """--tasks N: a whole number in [0, MAX_TASKS]."""
    from pmrobot.experiments.evaluation.tasks import MAX_TASKS

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of tasks, got {text!r}") from None
    if not 0 <= value <= MAX_TASKS:
        raise argparse.ArgumentTypeError(f"must be in [0, {MAX_TASKS}] (each pair costs about 30 episodes), got {value}")
    return value
