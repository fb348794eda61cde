"""Inputs that would exhaust the machine, tried as a user would write them by accident: each is
refused up front by the command, exit 1, one readable line naming the key and the limit, in seconds rather
than minutes and within 1 GiB (measured on the child process itself, with os.wait4)."""

import math
import os
import subprocess
import sys
import time

import pytest

from tests.paths import ROOT

WORLD = """name: {name}
bounds: [[0, 0], [{w}, {h}]]
start: {{position: [1, 1], heading_deg: 45}}
target: {{position: [{tx}, {ty}], radius: 0.3}}
regions:
{regions}
"""


def world(tmp_path, name="w", w=10, h=10, regions="  []", tx=9, ty=9):
    path = tmp_path / f"{name}.yaml"
    path.write_text(WORLD.format(name=name, w=w, h=h, tx=tx, ty=ty, regions=regions).replace("regions:\n  []", "regions: []"))
    return path


def circle(n: int, cx=5.0, cy=5.0, r=1.5) -> str:
    return ", ".join(f"[{cx + r * math.cos(2 * math.pi * i / n):.6f}, {cy + r * math.sin(2 * math.pi * i / n):.6f}]" for i in range(n))


def measured(*args: str, cwd) -> tuple[int, str, float, float]:
    """(exit status, stderr, wall seconds, peak resident MiB) of `pmrobot ARGS`."""
    began = time.monotonic()
    proc = subprocess.Popen([sys.executable, "-m", "pmrobot.cli", *args], cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    err = proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return proc.returncode, err, time.monotonic() - began, usage.ru_maxrss / 1024


def case_mm_world(tmp_path):
    return ["check-world", str(world(tmp_path, w=3000, h=2000, tx=2900, ty=1900))], "env.field_max_nodes"


def case_tiny_dt(tmp_path):
    (tmp_path / "c.yaml").write_text("env: {dt: 0.000000001}\n")
    return ["train", "paper", "--config", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "run")], "env.dt: must be in [0.001, 1] s"


def case_grid_2000(tmp_path):
    (tmp_path / "c.yaml").write_text("learner: {grid_size: 2000}\n")
    return ["train", "paper", "--config", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "run")], "learner.grid_size: must be in [2, 21]"


def case_point_by_point_circle(tmp_path):
    regions = f"  - {{name: ice, kind: slippery, polygon: [{circle(200_000)}]}}"
    return ["check-world", str(world(tmp_path, regions=regions))], "bytes (limit 262,144)"


def case_too_many_vertices(tmp_path):
    ring = ", ".join(f"[{i % 2},{i}]" for i in range(20_001))  # short to write, too many to check
    return ["check-world", str(world(tmp_path, regions=f"  - {{name: z, kind: danger, polygon: [{ring}]}}"))], "20,001 vertices (limit 20,000)"


def case_too_many_regions(tmp_path):
    regions = "\n".join(f"  - {{name: r{i}, kind: slippery, circle: {{center: [5, 5], radius: 0.1}}}}" for i in range(201))
    return ["check-world", str(world(tmp_path, regions=regions))], "201 regions (limit 200)"


def case_huge_sweep(tmp_path):
    (tmp_path / "s.yaml").write_text(f"name: s\nworlds: [{ROOT / 'worlds' / 'paper.yaml'}]\nseeds: 0-999\ngrid:\n  learner.gamma: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99]\n")
    return ["sweep", str(tmp_path / "s.yaml"), "--list"], "11,000 training runs (limit 10,000)"


def case_trials(tmp_path):
    return ["train", "paper", "--trials", "1000000000", "--out", str(tmp_path / "run")], "--trials: must be in [1, 100,000]"


def case_alias_bomb(tmp_path):
    """Nine levels of nine aliases: 9^9 leaves if anything expanded them; the loader reads nodes."""
    levels = ["&a [x, x, x, x, x, x, x, x, x]"] + [f"&{c} [{', '.join(['*' + p] * 9)}]" for p, c in zip("abcdefgh", "bcdefghi")]
    path = world(tmp_path)
    path.write_text(path.read_text() + f"robot: {{mass: [{', '.join(levels)}]}}\n")
    return ["check-world", str(path)], "robot.mass"


CASES = [case_mm_world, case_tiny_dt, case_grid_2000, case_point_by_point_circle, case_too_many_vertices, case_too_many_regions,
         case_huge_sweep, case_trials, case_alias_bomb]


@pytest.mark.parametrize("case", CASES, ids=[c.__name__[5:] for c in CASES])
def test_refused_up_front_in_one_line(case, tmp_path):
    args, fragment = case(tmp_path)
    status, err, seconds, peak_mib = measured(*args, cwd=tmp_path)
    assert status == 1 and fragment in err and "Traceback" not in err, err
    assert len(err.strip().splitlines()) == 1, err
    assert peak_mib < 1024, f"{peak_mib:.0f} MiB"
    # Not a speed test: what the limits refuse would take minutes (a 3000-vertex polygon's fields took
    # 62 s), and a refusal takes about a second; 15 s leaves room for a loaded machine.
    assert seconds < 15.0, f"{seconds:.1f} s"
    assert not (tmp_path / "run").exists(), "nothing written"
