"""Reading YAML through PyYAML's node tree so that every message keeps its file, line and column.

`NodeReader` holds the typed readers (mapping keys, numbers, text, booleans, lists, points) shared by
the world loader and the training-config loader. Each reader returns the value, or records a
`Problem` and raises `Invalid`; callers collect every problem before giving up.
"""

from __future__ import annotations

import difflib
import math
import re
from dataclasses import dataclass

import yaml

Point = tuple[float, float]


@dataclass(frozen=True)
class Problem:
    file: str
    line: int
    column: int
    path: str
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}:{self.column}"
        return f"{where}: {self.path}: {self.message}" if self.path else f"{where}: {self.message}"




class FileProblems(Exception):
    """A file the user gave has problems: `problems` lists every one, each with file, line, column and
    key path. World, config and sweep files raise it (as WorldError, ConfigError, SweepError); the CLI
    prints one line per problem and exits 1."""

    def __init__(self, problems: list[Problem]):
        self.problems = list(problems)
        super().__init__("\n".join(map(str, self.problems)))


def read_text(path, error: type[FileProblems]) -> str:
    """A file's UTF-8 text, or `error` with one problem saying why it cannot be read."""
    from pathlib import Path

    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise error([Problem(str(path), 1, 1, "", f"cannot read the file: {exc.strerror or exc}")]) from None
    except ValueError as exc:  # a name no file can have ("embedded null byte")
        raise error([Problem(repr(str(path)), 1, 1, "", f"cannot read the file: {exc}")]) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error([Problem(str(path), 1, 1, "", f"not UTF-8 text ({exc.reason} at byte {exc.start})")]) from None


class SAFE_LOADER(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """libyaml's safe loader where PyYAML has it (about ten times faster, the same nodes and marks).

    YAML 1.1 reads a number only with a decimal point and a signed exponent: `1e5`, `1.0e5` and `2E3`
    would be text. JSON and YAML 1.2 call them numbers, and so do our files (world, config, sweep and
    rules files alike): this loader resolves them as floats too."""


SAFE_LOADER.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


class Invalid(Exception):
    """A value failed its check; its problem is already recorded."""


def describe(node: yaml.Node) -> str:
    if isinstance(node, yaml.MappingNode):
        return "a mapping"
    if isinstance(node, yaml.SequenceNode):
        return "a list"
    tag = node.tag.rsplit(":", 1)[-1]
    value = node.value if len(node.value) <= 40 else node.value[:37] + "..."
    return {
        "null": "nothing (null)",
        "bool": f"the boolean {value}",
        "int": f"the number {value}",
        "float": f"the number {value}",
        "str": f"the text {value!r}",
    }.get(tag, f"{tag} {value!r}")


class NodeReader:
    def __init__(self, filename: str):
        self.filename = filename
        self.problems: list[Problem] = []

    # -- reporting ----------------------------------------------------------------------------

    def report(self, node: yaml.Node | None, path: str, message: str) -> None:
        mark = node.start_mark if node is not None else None
        line, column = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
        self.problems.append(Problem(self.filename, line, column, path, message))

    def fail(self, node: yaml.Node, path: str, message: str) -> Invalid:
        self.report(node, path, message)
        return Invalid()

    # -- typed readers: each returns the value or raises Invalid after reporting -------------

    def keys(self, node: yaml.Node, path: str, allowed: tuple[str, ...], required: tuple[str, ...] = ()) -> dict[str, yaml.Node]:
        """The mapping's value nodes by key; unknown, duplicate and missing keys are reported."""
        if not isinstance(node, yaml.MappingNode):
            raise self.fail(node, path, f"expected a mapping, got {describe(node)}")
        out: dict[str, yaml.Node] = {}
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else None
            if key is None or key_node.tag != "tag:yaml.org,2002:str":
                self.report(key_node, path, f"keys must be plain names, got {describe(key_node)}")
                continue
            sub = f"{path}.{key}" if path else key
            if key not in allowed:
                guess = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
                hint = f"; did you mean '{guess[0]}'?" if guess else f"; allowed: {', '.join(allowed)}"
                self.report(key_node, sub, f"unknown key '{key}'{hint}")
                continue
            if key in out:
                self.report(key_node, sub, f"duplicate key '{key}' (first at line {out[key].start_mark.line + 1})")
                continue
            out[key] = value_node
        for key in required:
            if key not in out:
                self.report(node, path, f"missing required key '{key}'")
        return out

    def number(self, node: yaml.Node, path: str) -> float:
        if isinstance(node, yaml.ScalarNode) and node.tag in ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float"):
            try:
                value = float(yaml.SafeLoader("").construct_object(node))
            except (ValueError, OverflowError, yaml.YAMLError):
                raise self.fail(node, path, f"cannot read {node.value!r} as a number") from None
            if not math.isfinite(value):
                raise self.fail(node, path, f"must be a finite number, got {node.value}")
            return value
        message = f"expected a number, got {describe(node)}"
        if isinstance(node, yaml.ScalarNode) and node.tag == "tag:yaml.org,2002:str":
            try:
                float(node.value)
                message += " (YAML reads it as text: write it unquoted, e.g. 1e5)"
            except ValueError:
                pass
        raise self.fail(node, path, message)

    def positive(self, node: yaml.Node, path: str) -> float:
        value = self.number(node, path)
        if value <= 0:
            raise self.fail(node, path, f"must be greater than 0, got {node.value}")
        return value

    def text(self, node: yaml.Node, path: str) -> str:
        if isinstance(node, yaml.ScalarNode) and node.tag == "tag:yaml.org,2002:str":
            return node.value
        hint = " (quote it)" if isinstance(node, yaml.ScalarNode) and node.tag != "tag:yaml.org,2002:null" else ""
        raise self.fail(node, path, f"expected text, got {describe(node)}{hint}")

    def sequence(self, node: yaml.Node, path: str) -> list[yaml.Node]:
        if not isinstance(node, yaml.SequenceNode):
            raise self.fail(node, path, f"expected a list, got {describe(node)}")
        return node.value

    def each(self, read, items: list[yaml.Node], path: str) -> list:
        """`read` every item (all of them, so that every problem is reported); Invalid if any failed."""
        values, failed = [], False
        for i, item in enumerate(items):
            try:
                values.append(read(item, f"{path}[{i}]"))
            except Invalid:
                failed = True
        if failed:
            raise Invalid()
        return values

    def point(self, node: yaml.Node, path: str) -> Point:
        items = self.sequence(node, path)
        if len(items) != 2:
            raise self.fail(node, path, f"expected a point [x, y], got a list of {len(items)}")
        x, y = self.each(self.number, items, path)
        return x, y

    def optional(self, read, mapping: dict[str, yaml.Node], key: str, path: str, default=None):
        """Read mapping[key] with `read` if present; the default if absent or invalid."""
        if key not in mapping:
            return default
        try:
            return read(mapping[key], f"{path}.{key}" if path else key)
        except Invalid:
            return default


    def boolean(self, node: yaml.Node, path: str) -> bool:
        if isinstance(node, yaml.ScalarNode) and node.tag == "tag:yaml.org,2002:bool":
            return bool(yaml.SafeLoader("").construct_object(node))
        raise self.fail(node, path, f"expected true or false, got {describe(node)}")

    def integer(self, node: yaml.Node, path: str) -> int:
        value = self.number(node, path)
        if value != int(value):
            raise self.fail(node, path, f"expected a whole number, got {node.value}")
        return int(value)

    def compose(self, text: str, empty_message: str) -> yaml.Node | None:
        """The document's root node, or None after reporting a syntax error or an empty document."""
        try:
            root = yaml.compose(text, Loader=SAFE_LOADER)
        except yaml.MarkedYAMLError as exc:
            mark = exc.problem_mark or exc.context_mark
            what = " ".join(s for s in (exc.context, exc.problem) if s) or "invalid YAML"
            self.problems.append(
                Problem(self.filename, mark.line + 1 if mark else 1, mark.column + 1 if mark else 1, "", f"YAML syntax error: {what}")
            )
            return None
        except (yaml.YAMLError, RecursionError, ValueError) as exc:
            self.problems.append(Problem(self.filename, 1, 1, "", f"YAML syntax error: {exc}"))
            return None
        if root is None:
            self.problems.append(Problem(self.filename, 1, 1, "", empty_message))
        return root

    def sorted_problems(self) -> list[Problem]:
        return sorted(self.problems, key=lambda p: (p.line, p.column))
