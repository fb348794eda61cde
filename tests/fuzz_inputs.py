"""The fuzz run of tests/test_fuzz_inputs.py, in a process of its own under a memory limit: random
but well-formed world files and training configs, extreme values drawn on purpose. Each must load,
build its environment and step, or be refused with problems (FileProblems); anything else, or a case
over its time budget, fails. Exit 0 when every case passed."""

import resource
import sys

MEMORY_LIMIT = 3 * 1024**3  # address space; resident memory stays far below it
resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))

import numpy as np  # noqa: E402
import yaml  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from pmrobot.env.world_env import WorldEnv  # noqa: E402
from pmrobot.files.yamlread import FileProblems  # noqa: E402
from pmrobot.learn.config import parse_config  # noqa: E402
from pmrobot.world.worldfile import load_world_text  # noqa: E402


def mostly(sane, extreme):
    """A sane value seven times in eight, an extreme one otherwise (a case has a dozen such draws)."""
    return st.integers(0, 7).flatmap(lambda k: st.sampled_from(extreme if k == 7 else sane))


EXTREME = mostly([0.3, 0.5, 1.0], [0.0, 1e-9, 1e-3, 7.5, 1e3, 1e6, 1e12, -1.0, -1e6])
SIZE = mostly([10.0, 12.0, 20.0], [1e-3, 0.5, 3.0, 300.0, 3e3, 1e5, 1e9])


@st.composite
def worlds(draw) -> str:
    w, h = draw(SIZE), draw(SIZE)
    x0, y0 = draw(mostly([0.0], [-5.0, 1e6])), draw(mostly([0.0], [2.0, -1e6]))

    def point(lo: float = 0.0, hi: float = 1.0):
        return [x0 + draw(st.floats(lo, hi)) * w, y0 + draw(st.floats(lo, hi)) * h]
    regions = []
    for i in range(draw(st.integers(0, 6))):
        kind = draw(st.sampled_from(["obstacle", "slippery", "danger"]))
        if draw(st.booleans()):
            radius = abs(draw(EXTREME))
            shape = {"circle": {"center": point(0.3, 0.7), "radius": min(radius, 0.2 * min(w, h)) if draw(mostly([True], [False])) else radius}}
        else:
            n = draw(st.sampled_from([3, 4, 7, 300]))
            c, r = point(0.3, 0.7), abs(draw(EXTREME)) or 1.0
            r = min(r, 0.2 * min(w, h)) if draw(mostly([True], [False])) else r
            shape = {"polygon": [[float(c[0] + r * np.cos(2 * np.pi * k / n)), float(c[1] + r * np.sin(2 * np.pi * k / n))] for k in range(n)]}
        region = {"name": f"r{i}", "kind": kind, **shape}
        if kind != "obstacle" and draw(st.booleans()):
            region["torque_scale"] = draw(st.sampled_from([1e-9, 0.2, 0.8, 1.0]))
        regions.append(region)
    doc = {
        "name": "fuzz",
        "bounds": [[x0, y0], [x0 + w, y0 + h]],
        "start": {"position": point(0.05, 0.2), "heading_deg": draw(EXTREME)},
        "target": {"position": point(0.8, 0.95), "radius": abs(draw(EXTREME))},
        "regions": regions,
    }
    if draw(st.integers(0, 3)) == 0:
        doc["robot"] = {draw(st.sampled_from(["mass", "wheel_radius", "footprint_radius", "drive_gain"])): abs(draw(EXTREME))}
    return yaml.safe_dump(doc)


@st.composite
def configs(draw) -> str:
    env = {"field_max_nodes": 100_000}  # the cost knob, held to a budget the fuzz can afford (every case under 30 s)
    for key, values in {
        "dt": [1e-9, 1e-3, 0.1, 1.0, 10.0],
        "substeps": [1, 4, 64, 1000],
        "time_limit_s": [0, 1e-3, 40, 1e9],
        "field_resolution_m": [1e-6, 0.005, 0.05, 2.0],
        "qnet_torque_bound": [1e-9, 0.004, 10.0],
    }.items():
        if draw(st.integers(0, 3)) == 0:
            env[key] = draw(st.sampled_from(values))
    doc = {"trials": draw(mostly([1000], [1, 10**9])), "env": env}
    if draw(st.integers(0, 3)) == 0:
        doc["learner"] = {"grid_size": draw(st.sampled_from([2, 5, 21, 2000])), "hidden": draw(st.sampled_from([1, 50, 10**6]))}
    return yaml.safe_dump(doc)


outcomes = {"stepped": 0, "refused": 0}


@settings(max_examples=int(sys.argv[1]) if len(sys.argv) > 1 else 60, deadline=30_000, derandomize=True,
          suppress_health_check=list(HealthCheck))
@given(worlds(), configs())
def case(world_text: str, config_text: str) -> None:
    try:
        world = load_world_text(world_text, "fuzz.yaml")
        cfg = parse_config(config_text, "fuzz-config.yaml")
        env = WorldEnv(world, cfg.env)
    except FileProblems as exc:
        assert exc.problems and all(str(p) for p in exc.problems)
        outcomes["refused"] += 1
        return
    env.reset(seed=0)
    for _ in range(3):
        env.step(np.zeros(2, dtype=np.float32))
    outcomes["stepped"] += 1


if __name__ == "__main__":
    case()
    print(f"fuzz: {outcomes['stepped']} stepped, {outcomes['refused']} refused")
