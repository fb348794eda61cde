"""Random worlds: the generator's settings (a YAML file of their own) and one world drawn as YAML text.

`draw_world_text(settings, seed, index, attempt)` draws a world from generator (seed, index, attempt)
and writes it as a world file's text: a room, a start in its lower-left part and a target in its
upper-right part, obstacles, slippery ground and danger (rotated rectangles and circles), one danger
region across the straight line from start to target, and a tasks section (start areas round the
start, targets round the target, one of each held out). Whether a draw is a good world (loads,
reachable, every task reachable) is the environment layer's to say (`pmrobot.env.generated`),
which redraws with the next attempt. The same (seed, index, attempt) gives the same text, byte for byte.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from pmrobot.files.yamlread import FileProblems, Invalid, NodeReader, read_text

Range = tuple[float, float]


class GeneratorError(FileProblems):
    """A generator settings file with problems (file, line, key, what is wrong, what would work)."""


class NoRoom(ValueError):
    """A draw found no place for one of its regions (the generator draws again)."""


@dataclass(frozen=True)
class GeneratorSettings:
    """Each knob is a [low, high] range drawn uniformly (counts: whole numbers, both ends included).
    The defaults draw maps like the shipped ones: 8-16 m rooms with a few regions of each kind."""

    width_m: Range = (8.0, 16.0)
    """the room's width"""
    height_m: Range = (8.0, 12.0)
    """the room's height"""
    obstacles: Range = (1, 3)
    """obstacle regions"""
    slippery: Range = (1, 3)
    """slippery regions"""
    danger: Range = (1, 2)
    """danger regions; the first lies across the straight line from start to target"""
    region_size_m: Range = (0.8, 2.4)
    """a rectangle's sides, a circle's diameter"""
    danger_on_line: Range = (0.08, 0.2)
    """the share of the straight line from start to target that the first danger region covers"""
    circle_share: Range = (0.3, 0.3)
    """the chance that a region is a circle (else a rectangle, at a random angle)"""
    task_targets: Range = (3, 3)
    """targets in the tasks section (one of them held out)"""

    def knob(self, name: str) -> Range:
        return getattr(self, name)


KNOBS = tuple(f.name for f in fields(GeneratorSettings))
COUNT_KNOBS = ("obstacles", "slippery", "danger", "task_targets")
LIMITS: dict[str, Range] = {
    "width_m": (4.0, 100.0), "height_m": (4.0, 100.0), "obstacles": (0, 20), "slippery": (0, 20), "danger": (0, 20),
    "region_size_m": (0.2, 20.0), "danger_on_line": (0.0, 0.6), "circle_share": (0.0, 1.0), "task_targets": (2, 8),
}
"""each knob's allowed values: rooms to 100 m (a field node every 5 cm), 20 regions of a kind, 2 to 8 targets (each a field solve)"""

MAX_COUNT = 10_000
"""the most worlds one generate-worlds call writes"""


def parse_generator_settings(text: str, filename: str = "<string>") -> GeneratorSettings:
    """The settings a generator file gives (its keys replace the defaults); GeneratorError listing every problem."""
    reader = NodeReader(filename)
    root = reader.compose(text, "the generator settings file is empty: give at least one knob, or leave --settings out")
    values = {}
    if root is not None:
        try:
            nodes = reader.keys(root, "", KNOBS)
        except Invalid:
            nodes = {}
        for name, node in nodes.items():
            try:
                items = reader.sequence(node, name)
                if len(items) != 2:
                    raise reader.fail(node, name, f"expected [low, high], got a list of {len(items)}")
                read = reader.integer if name in COUNT_KNOBS else reader.number
                low, high = reader.each(read, items, name)
            except Invalid:
                continue
            lo, hi = LIMITS[name]
            if not lo <= low <= high <= hi:
                reader.report(node, name, f"[low, high] within [{lo:g}, {hi:g}] with low <= high, got [{low:g}, {high:g}]")
                continue
            values[name] = (low, high)
    if reader.problems:
        raise GeneratorError(reader.sorted_problems())
    return GeneratorSettings(**values)


def load_generator_settings(path) -> GeneratorSettings:
    return parse_generator_settings(read_text(path, GeneratorError), str(path))


def settings_yaml(settings: GeneratorSettings) -> str:
    """The settings as a generator file (what `parse_generator_settings` reads back)."""
    return "".join(f"{name}: [{_number(a)}, {_number(b)}]\n" for name in KNOBS for a, b in [settings.knob(name)])


def world_name(seed: int, index: int) -> str:
    """World `index` of generator seed `seed`'s name, and its file's name without `.yaml`."""
    return f"gen-{seed}-{index:04d}"


def _number(x: float) -> str:
    return f"{x:g}" if float(x).is_integer() else f"{x:.4g}"


def _r(x: float) -> float:
    return round(float(x), 2)


def _rectangle(cx: float, cy: float, w: float, h: float, angle: float) -> list[tuple[float, float]]:
    c, s = math.cos(angle), math.sin(angle)
    return [(_r(cx + c * dx - s * dy), _r(cy + s * dx + c * dy)) for dx, dy in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2))]


def draw_world_text(settings: GeneratorSettings, seed: int, index: int, attempt: int = 0) -> str:
    """World `index` of generator seed `seed` (draw `attempt`) as world-file YAML."""
    rng = np.random.default_rng([seed, index, attempt])

    def uniform(name: str) -> float:
        low, high = settings.knob(name)
        return float(rng.uniform(low, high)) if high > low else float(low)

    def count(name: str) -> int:
        low, high = settings.knob(name)
        return int(rng.integers(int(low), int(high) + 1))

    w, h = _r(uniform("width_m")), _r(uniform("height_m"))
    start = (_r(rng.uniform(0.08, 0.2) * w), _r(rng.uniform(0.1, 0.3) * h))
    target = (_r(rng.uniform(0.8, 0.92) * w), _r(rng.uniform(0.7, 0.9) * h))
    heading = round(math.degrees(math.atan2(target[1] - start[1], target[0] - start[0])))
    keep_clear = (start, target)

    def clear_of_ends(cx: float, cy: float, reach: float) -> bool:
        return all(math.dist((cx, cy), p) > reach + 0.8 for p in keep_clear)

    lines = [
        f"# Drawn by pmrobot generate-worlds: generator seed {seed}, world {index}, draw {attempt}.",
        f"name: {world_name(seed, index)}",
        f"description: A generated {w:g} x {h:g} m room (generator seed {seed}, world {index}).",
        f"bounds: [[0, 0], [{w:g}, {h:g}]]",
        f"start:  {{position: [{start[0]:g}, {start[1]:g}], heading_deg: {heading}}}",
        f"target: {{position: [{target[0]:g}, {target[1]:g}], radius: 0.3}}",
        "regions:",
    ]
    length = math.dist(start, target)
    for kind in ("danger", "obstacle", "slippery"):
        for k in range(count("obstacles" if kind == "obstacle" else kind)):
            on_line = kind == "danger" and k == 0
            for _ in range(50):  # a place clear of the start and the target
                if on_line:  # a circle across the straight line, covering its share of it
                    t = rng.uniform(0.35, 0.65)
                    cx, cy = start[0] + t * (target[0] - start[0]), start[1] + t * (target[1] - start[1])
                    radius = max(0.2, uniform("danger_on_line") * length / 2)
                    shape = ("circle", _r(cx), _r(cy), _r(radius))
                    reach = radius
                else:
                    cx, cy = rng.uniform(0.1 * w, 0.9 * w), rng.uniform(0.1 * h, 0.9 * h)
                    if rng.random() < uniform("circle_share"):
                        radius = uniform("region_size_m") / 2
                        shape, reach = ("circle", _r(cx), _r(cy), _r(radius)), radius
                    else:
                        a, b = uniform("region_size_m"), uniform("region_size_m")
                        shape, reach = ("polygon", _rectangle(cx, cy, a, b, rng.uniform(0, math.pi))), math.hypot(a, b) / 2
                if clear_of_ends(cx, cy, reach):
                    break
            else:
                raise NoRoom(f"no place for {kind}-{k + 1} clear of the start and the target in 50 tries")
            lines.append(f"  - name: {kind}-{k + 1}")
            lines.append(f"    kind: {kind}")
            if shape[0] == "circle":
                lines.append(f"    circle: {{center: [{shape[1]:g}, {shape[2]:g}], radius: {shape[3]:g}}}")
            else:
                lines.append("    polygon: [" + ", ".join(f"[{x:g}, {y:g}]" for x, y in shape[1]) + "]")
    # Tasks: two start areas round the start (the second held out), targets round the target (the last held out).
    lines.append("tasks:")
    lines.append("  starts:")
    for k, (dx, dy) in enumerate(((-0.5, -0.5), (0.3, 0.3))):
        x0, y0 = max(0.4, start[0] + dx), max(0.4, start[1] + dy)
        box = [(x0, y0), (x0 + 0.8, y0), (x0 + 0.8, y0 + 0.8), (x0, y0 + 0.8)]
        held = ", held_out: true" if k == 1 else ""
        lines.append(f"    - {{name: start-{k + 1}, polygon: [" + ", ".join(f"[{_r(x):g}, {_r(y):g}]" for x, y in box) + f"], heading_deg: [{heading - 45}, {heading + 45}]{held}}}")
    lines.append("  targets:")
    targets = count("task_targets")
    for k in range(targets):
        angle = rng.uniform(0, 2 * math.pi)
        r = 0.0 if k == 0 else rng.uniform(0.4, 1.0)
        x = min(w - 0.4, max(0.4, target[0] + r * math.cos(angle)))
        y = min(h - 0.4, max(0.4, target[1] + r * math.sin(angle)))
        held = ", held_out: true" if k == targets - 1 else ""
        lines.append(f"    - {{position: [{_r(x):g}, {_r(y):g}]{held}}}")
    return "\n".join(lines) + "\n"
