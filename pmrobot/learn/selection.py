"""Selectors: which of the learned behaviours drives at each step (the paper's "the robot is able to
change the optimal behavior according to the situation after the learning").

A selector sees the situation (`SITUATION`: named, documented quantities) and the vector Q-net's
values over the torque grid, and picks the torque pair:

- `Fixed(b)`: behaviour b's argmax throughout (what `evaluate` runs per behaviour).
- `Rules(...)`: an ordered list of `when: CONDITION, use: BEHAVIOUR`; the first rule whose condition
  holds names the behaviour, the last has no condition. Conditions are comparisons of a quantity
  with a number joined by `and` / `or` (`and` binds tighter), parsed here by a small tokenizer and
  recursive descent, never by `eval`. A new behaviour takes over only after the one in charge has
  driven `min_dwell_s`, so rules cannot chatter between behaviours every step.
- `Weights(w)`: the argmax of sum_k w_k Qn_k over the grid, where Qn_k is component k's values
  min-max normalised over the grid at this state: w_k is the share of say objective k has among these
  torques, whatever the scale of its return. One-hot weights are the fixed behaviours exactly.
  Caveat (Russell & Zimdars 2003): each Q_k values its own greedy policy from the next state on, not
  the mixture actually driven, so the sum is a heuristic; docs/selectors.md measures how far it is off.
"""

from __future__ import annotations

import difflib
import operator
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.files.yamlread import FileProblems, Invalid, NodeReader, Problem, read_text

SITUATION = {
    "target_distance": "distance from the robot's centre to the target's centre [m]",
    "danger_distance": "distance from the robot's centre to the nearest danger region, 0 inside [m]",
    "obstacle_distance": "clearance between the footprint and the nearest obstacle, 0 in contact [m]",
    "terrain_scale": "the lower torque scale under the two wheels: 1 on plain ground, e.g. 0.8 on ice, 0.2 in danger",
    "energy_used": "commanded torque-seconds spent so far this episode, sum of (|u_r| + |u_l|) dt",
    "time": "simulated time since the start [s]",
    "speed": "the robot's speed [m/s]",
}
OPERATORS = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge, "==": operator.eq, "!=": operator.ne}
DEFAULT_MIN_DWELL_S = 0.5


def situation(obs: np.ndarray, info: dict, energy_used: float) -> dict[str, float]:
    """The named quantities from an observation and its info (WorldEnv's), and the energy so far."""
    scales = info.get("wheel_scales", (1.0, 1.0))
    return {
        "target_distance": float(info["target_distance"]),
        "danger_distance": float(info["danger_distance"]),
        "obstacle_distance": float(info["obstacle_clearance"]),
        "terrain_scale": float(min(scales)),
        "energy_used": float(energy_used),
        "time": float(info["time_s"]),
        "speed": float(info["speed"]),
    }


# -- conditions ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Comparison:
    quantity: str
    operator: str
    value: float

    def holds(self, s: dict[str, float]) -> bool:
        return OPERATORS[self.operator](s[self.quantity], self.value)

    def __str__(self) -> str:
        return f"{self.quantity} {self.operator} {self.value:g}"


@dataclass(frozen=True)
class Condition:
    """Disjunctive form: any of the groups holds, a group when all its comparisons hold."""

    groups: tuple[tuple[Comparison, ...], ...]

    def holds(self, s: dict[str, float]) -> bool:
        return any(all(c.holds(s) for c in group) for group in self.groups)

    def __str__(self) -> str:
        return " or ".join(" and ".join(map(str, g)) for g in self.groups)


class ConditionError(ValueError):
    """A condition does not parse; `offset` is the 0-based character where the problem is."""

    def __init__(self, message: str, offset: int):
        super().__init__(message)
        self.offset = offset


_TOKEN = re.compile(r"\s*(?:(?P<number>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<op><=|>=|==|!=|<|>)|(?P<word>[A-Za-z_][A-Za-z_0-9]*)|(?P<bad>\S))")


def _tokens(text: str) -> list[tuple[str, str, int]]:
    out, pos = [], 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:  # only trailing blanks remain
            break
        kind = m.lastgroup
        out.append((kind, m.group(kind), m.start(kind)))
        if kind == "bad":
            hint = " (write 'and' / 'or' for joining; no parentheses or arithmetic)" if m.group(kind) in "()&|+-*/" else ""
            raise ConditionError(f"unexpected character {m.group(kind)!r}{hint}", m.start(kind))
        pos = m.end()
    return out


def parse_condition(text: str) -> Condition:
    """`text` as comparisons `QUANTITY OP NUMBER` (or `NUMBER OP QUANTITY`) joined by `and` / `or`;
    ConditionError with the offset of the first problem."""
    tokens = _tokens(text)
    if not tokens:
        raise ConditionError("the condition is empty", 0)
    groups: list[tuple[Comparison, ...]] = []
    group: list[Comparison] = []
    i = 0
    end = len(text)

    def at(k: int) -> int:
        return tokens[k][2] if k < len(tokens) else end

    while True:
        if i + 1 >= len(tokens):
            raise ConditionError("expected a comparison such as 'danger_distance < 1.5'", at(i))
        k2, v2, p2 = tokens[i + 1]
        if k2 != "op":
            raise ConditionError(f"expected a comparison operator (one of {' '.join(OPERATORS)}), got {v2!r}", p2)
        if i + 2 >= len(tokens):
            raise ConditionError(f"expected a number after '{v2}'", end)
        (k1, v1, _), (k3, v3, _) = tokens[i], tokens[i + 2]
        if k1 == "word" and k3 == "number":
            name, op, number, name_at = v1, v2, float(v3), at(i)
        elif k1 == "number" and k3 == "word":  # 1.5 > danger_distance
            name, op, number, name_at = v3, {"<": ">", "<=": ">=", ">": "<", ">=": "<="}.get(v2, v2), float(v1), at(i + 2)
        else:
            raise ConditionError("a comparison is a quantity and a number, such as 'danger_distance < 1.5'", at(i))
        if name not in SITUATION:
            guess = difflib.get_close_matches(name, SITUATION, n=1, cutoff=0.5)
            hint = f"did you mean '{guess[0]}'? " if guess else ""
            raise ConditionError(f"unknown quantity '{name}' ({hint}known: {', '.join(SITUATION)})", name_at)
        group.append(Comparison(name, op, number))
        i += 3
        if i == len(tokens):
            groups.append(tuple(group))
            return Condition(tuple(groups))
        kind, word, pos = tokens[i]
        if kind == "word" and word in ("and", "or"):
            if word == "or":
                groups.append(tuple(group))
                group = []
            i += 1
            if i == len(tokens):
                raise ConditionError(f"expected a comparison after '{word}'", end)
            continue
        raise ConditionError(f"expected 'and' or 'or' between comparisons, got {word!r}", pos)


# -- selectors -------------------------------------------------------------------------------------


class Selector:
    """Picks a grid index from the Q values (objectives, candidates) and the situation. `driving` is
    the behaviour in charge after each `choose` (a name in OBJECTIVES, or 'weights')."""

    name = "selector"
    driving: str = ""

    def reset(self) -> None:
        pass

    def choose(self, q: np.ndarray, s: dict[str, float]) -> int:
        raise NotImplementedError


class Fixed(Selector):
    def __init__(self, behaviour: str):
        if behaviour not in OBJECTIVES:
            raise ValueError(f"behaviour must be one of {', '.join(OBJECTIVES)}, got {behaviour!r}")
        self.behaviour = self.driving = behaviour
        self.name = behaviour
        self._index = OBJECTIVES.index(behaviour)

    def choose(self, q: np.ndarray, s: dict[str, float]) -> int:
        return int(np.argmax(q[self._index]))


@dataclass(frozen=True)
class Rule:
    use: str
    when: Condition | None = None  # None: always (the last rule)


class Rules(Selector):
    def __init__(self, rules: list[Rule], min_dwell_s: float = DEFAULT_MIN_DWELL_S, name: str = "rules"):
        if not rules or rules[-1].when is not None:
            raise ValueError("the last rule must have no condition (the behaviour when no other rule holds)")
        self.rules, self.min_dwell_s, self.name = tuple(rules), float(min_dwell_s), name
        self.reset()

    def reset(self) -> None:
        self.driving = ""
        self._since = 0.0
        self.switches = 0

    def wanted(self, s: dict[str, float]) -> str:
        return next(rule.use for rule in self.rules if rule.when is None or rule.when.holds(s))

    def choose(self, q: np.ndarray, s: dict[str, float]) -> int:
        wanted = self.wanted(s)
        if not self.driving:
            self.driving, self._since = wanted, s["time"]
        elif wanted != self.driving and s["time"] - self._since >= self.min_dwell_s - 1e-9:
            self.driving, self._since = wanted, s["time"]
            self.switches += 1
        return int(np.argmax(q[OBJECTIVES.index(self.driving)]))


class Weights(Selector):
    def __init__(self, weights):
        w = np.asarray(weights, dtype=np.float64)
        if w.shape != (len(OBJECTIVES),) or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
            raise ValueError(f"weights are {len(OBJECTIVES)} numbers >= 0, not all 0, one per objective ({', '.join(OBJECTIVES)})")
        self.weights = w / w.sum()
        self.name = "weights " + ",".join(f"{x:g}" for x in self.weights)
        self.driving = "weights"

    def choose(self, q: np.ndarray, s: dict[str, float]) -> int:
        return int(np.argmax(self.weights @ normalised(q)))


def normalised(q: np.ndarray) -> np.ndarray:
    """Each component's grid values min-max scaled to [0, 1] (all 0 where a component is flat)."""
    q = np.asarray(q, dtype=np.float64)
    low = q.min(axis=1, keepdims=True)
    span = q.max(axis=1, keepdims=True) - low
    return np.divide(q - low, span, out=np.zeros_like(q), where=span > 0)


# -- rules files -----------------------------------------------------------------------------------


class RulesError(FileProblems):
    """A rules file could not be loaded; `problems` lists every reason."""


def load_rules(path: str | Path) -> Rules:
    return parse_rules(read_text(path, RulesError), str(path), Path(path).stem)


def parse_rules(text: str, filename: str = "<string>", name: str = "rules") -> Rules:
    """A `Rules` selector from YAML text:

        min_dwell_s: 1.0          # optional (default 0.5)
        rules:
          - {when: "danger_distance < 1.5", use: safe}
          - {use: hasty}
    """
    reader = NodeReader(filename)
    root = reader.compose(text, "the file is empty: expected 'rules:' with a list of {when, use}")
    if root is None:
        raise RulesError(reader.problems)
    rules: list[Rule] = []
    min_dwell = DEFAULT_MIN_DWELL_S
    try:
        top = reader.keys(root, "", ("rules", "min_dwell_s"), required=("rules",))
    except Invalid:
        raise RulesError(reader.sorted_problems()) from None
    if "min_dwell_s" in top:
        try:
            min_dwell = reader.number(top["min_dwell_s"], "min_dwell_s")
            if min_dwell < 0:
                reader.report(top["min_dwell_s"], "min_dwell_s", f"must be 0 or more, got {top['min_dwell_s'].value}")
        except Invalid:
            pass
    if "rules" in top:
        try:
            items = reader.sequence(top["rules"], "rules")
        except Invalid:
            items = []
        if "rules" in top and isinstance(top["rules"], yaml.SequenceNode) and not items:
            reader.report(top["rules"], "rules", "the list is empty: give at least one rule, the last without 'when'")
        unconditional_at = None
        for i, item in enumerate(items):
            path = f"rules[{i}]"
            try:
                keys = reader.keys(item, path, ("when", "use"), required=("use",))
            except Invalid:
                continue
            use = None
            if "use" in keys:
                try:
                    use = reader.text(keys["use"], f"{path}.use")
                    if use not in OBJECTIVES:
                        guess = difflib.get_close_matches(use, OBJECTIVES, n=1, cutoff=0.5)
                        hint = f"did you mean '{guess[0]}'? " if guess else ""
                        reader.report(keys["use"], f"{path}.use", f"unknown behaviour '{use}' ({hint}one of {', '.join(OBJECTIVES)})")
                        use = None
                except Invalid:
                    pass
            when = None
            if "when" in keys:
                node = keys["when"]
                try:
                    source = reader.text(node, f"{path}.when")
                    when = parse_condition(source)
                except Invalid:
                    use = None
                except ConditionError as exc:
                    column = node.start_mark.column + 1 + (1 if node.style in ("'", '"') else 0) + exc.offset
                    reader.problems.append(Problem(filename, node.start_mark.line + 1, column, f"{path}.when", str(exc)))
                    use = None
            if unconditional_at is not None:
                reader.report(item, path, f"never reached: rules[{unconditional_at}] has no 'when' and always applies")
            elif "when" not in keys:
                unconditional_at = i
            if use is not None:
                rules.append(Rule(use, when))
        if items and unconditional_at is None:
            reader.report(items[-1], f"rules[{len(items) - 1}]", "the last rule must have no 'when': the behaviour when no other rule holds")
    if reader.problems:
        raise RulesError(reader.sorted_problems())
    return Rules(rules, min_dwell, name)


def selector_from(spec) -> Selector:
    """A Selector from: a Selector; a behaviour's name ('safe'); a rules file's path; a sequence of
    three weights."""
    if isinstance(spec, Selector):
        return spec
    if isinstance(spec, str | Path):
        text = str(spec)
        if text in OBJECTIVES:
            return Fixed(text)
        return load_rules(spec)
    return Weights(spec)
