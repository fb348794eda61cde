"""pmrobot bench and the benchmark probes: they run and report every rate (their figures are measured, not asserted)."""

import json
import subprocess
import sys

import pytest

from tests.paths import ROOT


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pmrobot.cli", *args], capture_output=True, text=True, cwd=ROOT)


@pytest.mark.expensive
def test_bench_json_reports_every_rate():
    proc = run("bench", "--repeats", "1", "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    for key in ("pymunk_steps_per_s", "env_steps_per_s", "train_steps_per_s", "seeds8_robot_steps_per_s", "trial_s", "paper_recipe_projected_s",
                "rgb_array_frames_per_s", "rgb_array_full_redraw_frames_per_s"):
        assert out[key] > 0, key
    assert out["ratios"]["env_cost_over_bare_pymunk"] > 1, "an environment step costs more than its bare pymunk steps"
    assert out["learner_step_us"]["1"] > 0 and out["learner_step_us"]["8"] > 0 and out["robot_floor_us"] > 0
    r = out["ratios"]
    floor, one, many = out["robot_floor_us"], out["learner_step_us"]["1"], out["learner_step_us"]["8"]
    assert r["seeds8_ceiling"] == pytest.approx(8 * (one + floor) / (many + 8 * floor))
    assert out["range_beams"] == 16 and r["env_step_with_16_beams_over_without"] > 0
    from pmrobot.experiments.bench import format_bench

    assert "range sensor" in format_bench(out)


def test_numpy_env_probe_runs(capsys):
    """The README's probe of a numpy step over robots: it runs and prints its figures."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("numpy_env_probe", ROOT / "benchmarks" / "numpy_env_probe.py")
    probe = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(probe)
    probe.main(robots=3, steps=20, repeats=1)
    out = capsys.readouterr().out
    assert "us per robot" in out and "numpy arctan2 != math.atan2" in out
