"""Sweep files -> `Sweep` (`load_sweep`): every key checked like a world file, each problem with
file:line:column; the cells are every arm (world x config x overrides) times every seed.

A sweep file:

    name: ablation                  # the sweep folder is runs/<name> unless --out says otherwise
    worlds: [worlds/paper.yaml]     # one or more world files; a world-set file trains one policy across its worlds
    configs: [train/aligned.yaml]   # one or more training configs (default: the built-in defaults)
    seeds: 0-9                      # a range, or a list [0, 3, 5]
    trials: 1000                    # optional: overrides every config's trials
    grid:                           # optional: config keys and the values to try, crossed
      learner.cross_criticism: [true, false]
    evaluate_worlds: [maps/unseen]  # optional: every cell also driven on these worlds (evaluate --worlds)

Paths are relative to the sweep file.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from pmrobot.files.yamlread import FileProblems, Invalid, NodeReader, read_text
from pmrobot.learn.config import MAX_TRIALS, ConfigError, TrainConfig, load_config, parse_config, parse_seeds
from pmrobot.world.worldfile import WorldError, load_world
from pmrobot.world.worldset import entry_path, is_world_set, world_set_paths


@dataclass(frozen=True)
class _SetName:
    name: str


def _world_or_set(path: Path):
    """A world file's World; a world-set file's name (its stem), after loading every world it names."""
    if not is_world_set(path):
        return load_world(path)
    for world in world_set_paths([path]):
        load_world(world)
    return _SetName(path.stem)

MAX_SWEEP_CELLS = 10_000
"""training runs in one sweep: 10,000 runs of a minute are a week of one core"""
SWEEP_KEYS = ("name", "worlds", "configs", "seeds", "trials", "grid", "evaluate_worlds")


class SweepError(FileProblems):
    """A sweep file could not be loaded, or a sweep cannot run; `problems` lists every reason."""


@dataclass(frozen=True)
class Cell:
    name: str
    """folder name under the sweep folder's cells/: <world>-<config>[-key=value...]-seed<S>"""
    arm: str
    """the cell's name without its seed: cells of one arm differ only in the seed"""
    family: str
    """<world>-<config>: arms of one family differ only in the grid's overrides"""
    world: str
    config: TrainConfig
    overrides: tuple[tuple[str, object], ...]
    evaluate_worlds: tuple[str, ...] = ()
    """worlds the cell is also evaluated on (`pmrobot evaluate --worlds`), as paths or shipped names"""


@dataclass(frozen=True)
class Sweep:
    name: str
    source: Path
    cells: tuple[Cell, ...]


def _value_text(value) -> str:
    return "true" if value is True else "false" if value is False else str(value)


def _override(base: TrainConfig, key: str, value) -> TrainConfig:
    """`base` with config key 'section.key' (or a top-level key) set to `value`, checked as a config file would be."""
    section, _, name = key.rpartition(".")
    doc = {section: {name: value}} if section else {name: value}
    return parse_config(yaml.safe_dump(doc), "<override>", base)


def load_sweep(path: str | Path) -> Sweep:
    path = Path(path)
    reader = NodeReader(str(path))
    text = read_text(path, SweepError)
    root = reader.compose(text, "the sweep file is empty")
    if root is None:
        raise SweepError(reader.problems)
    try:
        top = reader.keys(root, "", SWEEP_KEYS, required=("name", "worlds", "seeds"))
    except Invalid:
        raise SweepError(reader.sorted_problems()) from None
    here = path.parent

    def files(key: str, loader) -> list[tuple[str, object]]:
        if key not in top:
            return []
        node = top[key]
        items = node.value if isinstance(node, yaml.SequenceNode) else [node]
        out = []
        for i, item in enumerate(items):
            where = f"{key}[{i}]" if isinstance(node, yaml.SequenceNode) else key
            try:
                name = reader.text(item, where)
            except Invalid:
                continue
            file = here / name
            try:
                out.append((str(file), loader(file)))
            except (WorldError, ConfigError) as exc:
                reader.report(item, where, f"{name}: " + "; ".join(
                    p.message if p.message.startswith("cannot read") else f"line {p.line}: {p.path + ': ' if p.path else ''}{p.message}"
                    for p in exc.problems
                ))
        if not items:
            reader.report(node, key, "must name at least one file")
        return out

    name = reader.optional(reader.text, top, "name", "")
    worlds = files("worlds", _world_or_set)
    unseen: list[str] = []
    if "evaluate_worlds" in top:
        node = top["evaluate_worlds"]
        try:
            for i, item in enumerate(reader.sequence(node, "evaluate_worlds")):
                try:
                    name = reader.text(item, f"evaluate_worlds[{i}]")
                except Invalid:
                    continue
                spec = entry_path(here, name)
                try:
                    named = world_set_paths([spec])
                    for world in named:
                        load_world(world)  # every world checked now, not after the cells have trained
                    unseen += [str(p) for p in named]
                except WorldError as exc:
                    reader.report(item, f"evaluate_worlds[{i}]", f"{name}: " + "; ".join(p.message for p in exc.problems))
        except Invalid:
            pass
    configs = files("configs", load_config) or [("defaults", TrainConfig())]
    seeds: tuple[int, ...] = ()
    if "seeds" in top:
        node = top["seeds"]
        try:
            if isinstance(node, yaml.SequenceNode):
                seeds = tuple(reader.each(reader.integer, node.value, "seeds"))
                if len(set(seeds)) != len(seeds) or any(s < 0 for s in seeds):
                    reader.report(node, "seeds", "seeds must be distinct and not negative")
            else:
                seeds = parse_seeds(str(yaml.SafeLoader("").construct_object(node)))
        except Invalid:
            pass
        except ValueError as exc:
            reader.report(node, "seeds", str(exc))
    trials = reader.optional(reader.integer, top, "trials", "")
    if trials is not None and not 1 <= trials <= MAX_TRIALS:
        reader.report(top["trials"], "trials", f"must be in [1, {MAX_TRIALS:,}]")
    grid: list[tuple[str, list]] = []
    if "grid" in top:
        node = top["grid"]
        named = tuple(k.value for k, _ in node.value if isinstance(k, yaml.ScalarNode)) if isinstance(node, yaml.MappingNode) else ()
        try:
            entries = reader.keys(node, "grid", named)  # any config key; checked value by value below
        except Invalid:
            entries = {}
        # each value is checked on the first config with the earlier keys' first values applied, so that
        # a key that depends on another (env.standby_power on env.energy_measure) can follow it
        context = configs[0][1]
        for key, node in entries.items():
            try:
                items = reader.sequence(node, f"grid.{key}")
            except Invalid:
                continue
            values = []
            for i, item in enumerate(items):
                value = yaml.SafeLoader("").construct_object(item) if isinstance(item, yaml.ScalarNode) else None
                try:
                    _override(context, key, value)
                    values.append(value)
                except ConfigError as exc:
                    reader.report(item, f"grid.{key}[{i}]", "; ".join(p.message for p in exc.problems))
            if key in ("seed", "trials"):
                own = "seeds" if key == "seed" else "trials"
                reader.report(node, f"grid.{key}", f"give {own} with the sweep file's own '{own}' key, not in the grid")
            elif not values and not reader.problems:
                reader.report(node, f"grid.{key}", "must list at least one value")
            if values:
                context = _override(context, key, values[0])
            grid.append((key, values))
    count = len(worlds) * len(configs) * len(seeds) * math.prod(len(values) for _, values in grid)
    if count > MAX_SWEEP_CELLS:
        reader.report(top.get("seeds", root), "seeds" if "seeds" in top else "", (
            f"{len(worlds)} world(s) x {len(configs)} config(s) x {math.prod(len(v) for _, v in grid)} grid point(s) x "
            f"{len(seeds)} seed(s) is {count:,} training runs (limit {MAX_SWEEP_CELLS:,}): split the sweep into several files"
        ))
    if reader.problems:
        raise SweepError(reader.sorted_problems())

    cells = []
    for (world_file, world), (config_file, base) in itertools.product(worlds, configs):
        if trials is not None:
            base = dataclasses.replace(base, trials=trials)
        for combo in itertools.product(*[[(key, v) for v in values] for key, values in grid]):
            cfg = base
            try:
                for key, value in combo:
                    cfg = _override(cfg, key, value)
            except ConfigError as exc:
                reader.report(top["grid"], "grid", f"{Path(config_file).name} with {dict(combo)}: " + "; ".join(p.message for p in exc.problems))
                continue
            family = f"{world.name}-{Path(config_file).stem}"
            arm = "-".join([family] + [f"{key.rpartition('.')[2]}={_value_text(v)}" for key, v in combo])
            for seed in seeds:
                cells.append(Cell(f"{arm}-seed{seed}", arm, family, world_file, dataclasses.replace(cfg, seed=seed), tuple(combo), tuple(unseen)))
    if reader.problems:
        raise SweepError(reader.sorted_problems())
    return Sweep(name, path, tuple(cells))
