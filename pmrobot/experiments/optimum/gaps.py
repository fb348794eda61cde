"""The reference optimum beside the behaviours: the optima that ship with the worlds (`worlds/optima/`,
made by `pmrobot optimum WORLD --config train/aligned.yaml -o worlds/optima/WORLD.json`), found for a
run by its world's geometry and its torque box, and each behaviour's gap to them. No CasADi needed.

Gaps, positive where the behaviour falls short: energy above the least energy [%], time above the
least time [%], minimum distance from danger short of the safe optimum's [m], time in danger above
it [s]. A gap below minus `TOLERANCE_PCT` (or `TOLERANCE_M`) means a behaviour beat the "optimum":
a bug in one of the two, and the read-outs say so.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path

from pmrobot.env.settings import EnvConfig
from pmrobot.world.worldfile import World

TOLERANCE_PCT = 2.0
"""a behaviour may come this close to beating the optimum's energy or time: the replay's tolerance"""
TOLERANCE_M = 0.05
"""... and this close to its distance from danger [m]"""


class OptimumFileError(Exception):
    """An optimum file that cannot be read, or that is another world's or another torque box's."""


def fingerprint(world: World) -> str:
    """A digest of what the optimum depends on: bounds, start, target, robot and regions (not the
    name, the description, the file's place or its tasks section: the optimum is of the world's own task)."""
    data = dataclasses.asdict(world)
    for key in ("name", "description", "source", "key_lines", "tasks"):
        data.pop(key, None)
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


def shipped_optima() -> list[Path]:
    from importlib.resources import files

    folder = files("pmrobot.worlds") / "optima"
    return sorted(Path(str(f)) for f in folder.iterdir() if f.name.endswith(".json")) if folder.is_dir() else []


def read_optimum(path: str | Path) -> dict:
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise OptimumFileError(f"{path}: not a readable optimum file ({exc})") from None
    if not isinstance(data, dict) or not {"fingerprint", "dt", "settings"} <= data.keys():
        raise OptimumFileError(f"{path}: not an optimum file (made by pmrobot optimum -o FILE.json)")
    return data


def torque_box(cfg: EnvConfig) -> float:
    """|u| per wheel the behaviours reach on a straight: the controller's forward torque plus the Q-net's bound."""
    return cfg.controller.forward_torque + cfg.qnet_torque_bound


def energy_key(cfg: EnvConfig) -> dict:
    """What an optimum file says of the energy measure it minimised (files without it: 'torque')."""
    key = {"energy_measure": cfg.energy_measure, **({"motor_constant": cfg.motor_constant} if cfg.energy_measure == "electrical" else {})}
    return {**key, "standby_power": cfg.standby_power} if cfg.standby_power else key


def matches(data: dict, world: World, cfg: EnvConfig) -> bool:
    bound = torque_box(cfg)
    same_energy = {"energy_measure": data.get("energy_measure", "torque"), **{k: data[k] for k in ("motor_constant", "standby_power") if data.get(k)}} == energy_key(cfg)
    return data["fingerprint"] == fingerprint(world) and data["dt"] == cfg.dt and abs(data["settings"]["torque_bound"] - bound) < 1e-12 and same_energy


def optimum_for(world: World, cfg: EnvConfig, path: str | Path | None = None) -> dict | None:
    """The optimum of this world and torque box: from `path` (OptimumFileError if it is another's), else
    the shipped one that matches, else None."""
    if path is not None:
        data = read_optimum(path)
        if not matches(data, world, cfg):
            raise OptimumFileError(
                f"{path} is the optimum of '{data.get('world')}' with |u| <= {data['settings']['torque_bound']:g}, dt {data['dt']:g} s and the "
                f"{data.get('energy_measure', 'torque')} energy measure, not of this run's world '{world.name}', torque box and energy measure; make one with pmrobot optimum WORLD --config CONFIG -o FILE.json"
            )
        return {**data, "source": str(path)}
    for candidate in shipped_optima():
        data = read_optimum(candidate)
        if matches(data, world, cfg):
            return {**data, "source": f"shipped: {candidate.name}"}
    return None


def summary(optimum: dict) -> dict:
    """The optimum's figures per objective, without the torques."""
    keep = ("reached", "time_s", "energy", "danger_time_s", "min_danger_distance_m", "collisions", "exposure_m")
    return {o: {k: optimum[o][k] for k in keep if k in optimum[o]} for o in ("energy", "hasty", "safe") if o in optimum}


def stored_optimum(evaluation: dict) -> dict | None:
    """The optimum's figures an evaluation.json carries (its "optimum" without the source), or None."""
    return {k: v for k, v in (evaluation.get("optimum") or {}).items() if k != "source"} or None


def gaps(behaviours: dict[str, dict], optimum: dict) -> dict[str, dict]:
    """Per row of an evaluation (behaviours, best constants, the controller alone): its gaps to each optimum."""
    out = {}
    for name, m in behaviours.items():
        if not m.get("reached"):
            continue
        g = {}
        if "energy" in optimum:
            g["energy_pct"] = round(100 * (m["energy"] / optimum["energy"]["energy"] - 1), 3)
        if "hasty" in optimum:
            g["time_pct"] = round(100 * (m["time_s"] / optimum["hasty"]["time_s"] - 1), 3)
        if "safe" in optimum:
            g["safe_distance_m"] = round(optimum["safe"]["min_danger_distance_m"] - m["min_danger_distance_m"], 3)
            g["safe_danger_s"] = round(m["danger_time_s"] - optimum["safe"]["danger_time_s"], 3)
        out[name] = g
    return out


def own_gap(name: str, g: dict) -> tuple[str, float] | None:
    """(key, value) of the gap on the row's own objective (the controller alone: None)."""
    base = name.split("_", 1)[1] if name.startswith("constant_") else name
    key = {"energy": "energy_pct", "hasty": "time_pct", "safe": "safe_distance_m"}.get(base)
    return (key, g[key]) if key in g else None


def beaten(all_gaps: dict[str, dict]) -> list[str]:
    """Rows that beat an optimum by more than the tolerance, with the gap: each one a bug to find."""
    out = []
    for name, g in all_gaps.items():
        for key, value in g.items():
            limit = -TOLERANCE_M if key == "safe_distance_m" else -TOLERANCE_PCT if key.endswith("_pct") else None
            if limit is not None and value < limit:
                out.append(f"{name} {key} {value:+.2f}")
    return out


def optimum_of_run(run_dir: str | Path) -> dict | None:
    """The shipped optimum matching a run folder's world and torque box (its figures and source), or None."""
    from pmrobot.learn.config import load_config
    from pmrobot.world.worldfile import load_world

    run_dir = Path(run_dir)
    found = optimum_for(load_world(run_dir / "world.yaml"), load_config(run_dir / "config.yaml").env)
    return None if found is None else {"source": found["source"], **summary(found)}
