"""Which worlds a list of world arguments names: world files, folders of them, and world-set files.

A world-set file is a YAML file with one key, `worlds`, a list of entries, each a world file or a
folder (relative to the set file), or a shipped world's name:

    # train/general-maps.yaml
    worlds:
      - generated/          # every *.yaml in the folder, in name order
      - paper               # a shipped world
      - ../my-maps/hall.yaml

Training across worlds (`pmrobot train A.yaml B.yaml DIR/ SET.yaml`) and evaluation on a set
(`pmrobot evaluate RUN --worlds ...`) read their arguments through `world_set_paths`. Nothing is
executed: the set file is read with the safe loader, like every other file.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from pmrobot.files.yamlread import SAFE_LOADER, Problem, describe, read_text
from pmrobot.world.worldfile import WorldError, world_path

MAX_WORLDS = 10_000
"""worlds in one set at most (each needs its own cost-to-go fields)"""

SET_KEY = "worlds"


def world_set_paths(specs: list[str | Path]) -> list[Path]:
    """The world files named by `specs` in order: a folder gives its *.yaml files in name order, a
    world-set file its entries; anything else is a world file or a shipped world's name
    (`world_path`). WorldError for a folder without worlds, a set file with a bad entry, a file named
    twice, or more than MAX_WORLDS worlds."""
    out: list[Path] = []
    for spec in specs:
        out += _expand(spec, None, depth=0)
    seen: dict[Path, int] = {}
    for path in out:
        key = path.resolve()
        if key in seen:
            raise WorldError([Problem(str(path), 1, 1, "", "this world is named twice in the set (train on each world once; "
                                      "copy the file under another name to weight it)")])
        seen[key] = 1
    if not out:
        raise WorldError([Problem(" ".join(map(str, specs)) or "<no worlds>", 1, 1, "", "names no world file")])
    if len(out) > MAX_WORLDS:
        raise WorldError([Problem(str(specs[0]), 1, 1, "", f"names {len(out):,} worlds, more than the {MAX_WORLDS:,} a set may hold")])
    return out


def is_world_set(path: str | Path) -> bool:
    """Whether `path` is a world-set file (a YAML file whose top level is `worlds:` alone)."""
    path = Path(path)
    return path.is_file() and path.suffix in (".yaml", ".yml") and _set_node(path) is not None


def _expand(spec: str | Path, where: Problem | None, depth: int) -> list[Path]:
    path = Path(spec)
    if path.is_dir():
        found = sorted(p for p in path.iterdir() if p.suffix in (".yaml", ".yml") and p.is_file())
        if not found:
            at = where or Problem(str(path), 1, 1, "", "")
            raise WorldError([Problem(at.file, at.line, at.column, at.path, f"the folder {path} holds no world files (*.yaml)")])
        return found
    if path.is_file() and path.suffix in (".yaml", ".yml"):
        node = _set_node(path)
        if node is not None:
            if depth > 0:
                raise WorldError([Problem(str(path), 1, 1, SET_KEY, "a world-set file may not name another set file; list its worlds or folders")])
            out = []
            for entry, problem in _set_entries(path, node):
                out += _expand(entry, problem, depth + 1)
            return out
    try:
        return [world_path(path)]
    except WorldError as exc:
        if where is None:
            raise
        raise WorldError([Problem(where.file, where.line, where.column, where.path, exc.problems[0].message)]) from None


def _set_node(path: Path) -> yaml.Node | None:
    """A world-set file's `worlds` node, or None if `path` is not a set file (its top level is not a
    mapping of `worlds` alone)."""
    text = read_text(path, WorldError)
    try:
        node = yaml.compose(text, Loader=SAFE_LOADER)
    except yaml.YAMLError:
        return None  # not ours to judge: the world loader reports it
    if not isinstance(node, yaml.MappingNode) or [k.value for k, _ in node.value] != [SET_KEY]:
        return None
    return node.value[0][1]


def _set_entries(path: Path, entries: yaml.Node) -> list[tuple[Path, Problem]]:
    """A world-set file's entries, each resolved against the file's folder, with where it stands in the file."""
    if not isinstance(entries, yaml.SequenceNode) or not entries.value:
        mark = entries.start_mark
        raise WorldError([Problem(str(path), mark.line + 1, mark.column + 1, SET_KEY,
                                  f"expected a list of world files or folders, got {describe(entries)}")])
    out = []
    for i, item in enumerate(entries.value):
        mark = item.start_mark
        problem = Problem(str(path), mark.line + 1, mark.column + 1, f"{SET_KEY}[{i}]", "")
        if not isinstance(item, yaml.ScalarNode) or item.tag != "tag:yaml.org,2002:str" or not item.value:
            raise WorldError([Problem(problem.file, problem.line, problem.column, problem.path,
                                      f"expected a world file, a folder or a shipped world's name, got {describe(item)}")])
        out.append((entry_path(path.parent, item.value), problem))
    return out


def entry_path(folder: Path, entry: str) -> Path:
    """A set entry as a path: relative to `folder` where it is a path (it exists there, has a folder
    part or a suffix), else as given (a shipped world's name)."""
    name = Path(entry)
    relative = folder / name
    return relative if relative.exists() or len(name.parts) > 1 or name.suffix else name
