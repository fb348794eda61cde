"""Generated worlds that pass `check-world`: each draw of `pmrobot.world.generator` is loaded as a
world file, its cost-to-go fields solved (the start reaches the target), and its tasks checked (room
in every start area, every target reachable from each); a draw that fails is drawn again with the
next attempt, and the redraws are counted."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from pmrobot.env.fields import NoRoute
from pmrobot.env.settings import EnvConfig, world_fields
from pmrobot.env.tasks import task_set
from pmrobot.files.yamlread import FileProblems, Problem
from pmrobot.world.generator import GeneratorSettings, NoRoom, draw_world_text, world_name
from pmrobot.world.worldfile import WorldError, load_world_text

MAX_REDRAWS = 200
"""draws of one world before the generator gives up on its settings"""


class GenerationFailed(FileProblems):
    """A world could not be drawn within MAX_REDRAWS: the settings leave no room (the last draw's problem is named)."""


@dataclass(frozen=True)
class GeneratedWorld:
    name: str
    text: str
    redraws: int
    """draws that failed before this one"""


def generate_worlds(settings: GeneratorSettings, count: int, seed: int, progress: Callable[[int, int], None] | None = None) -> list[GeneratedWorld]:
    """`count` worlds of generator seed `seed`, each the first draw that passes the checks."""
    out = []
    for index in range(count):
        for attempt in range(MAX_REDRAWS + 1):
            name = world_name(seed, index)
            try:
                text = draw_world_text(settings, seed, index, attempt)
            except NoRoom as exc:
                last = Problem(f"{name}.yaml", 1, 1, "regions", str(exc))
                continue
            try:
                world = load_world_text(text, f"{name}.yaml")
                world_fields(EnvConfig(), world)
                if world.tasks is not None:
                    task_set(world)
            except (WorldError, NoRoute) as exc:
                last = exc.problems[0]
                continue
            out.append(GeneratedWorld(name, text, attempt))
            break
        else:
            raise GenerationFailed([Problem(last.file, last.line, last.column, last.path,
                                            f"{last.message} (and in all {MAX_REDRAWS + 1} draws of world {index}: the generator's settings "
                                            "leave too little room; allow fewer or smaller regions, or a larger room)")])
        if progress is not None:
            progress(index + 1, count)
    return out
