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


def test_bench_learners_reports_refits_projections_and_robots_side_by_side():
    """`--learners` on a tiny config: every arm timed, a refit at each store size, projections that
    add up, and robots side by side that collect the same transitions as one robot."""
    from pmrobot.experiments.bench import compare_learners, format_learners, projected_run_s
    from pmrobot.learn.config import TrainConfig
    from pmrobot.learn.learner_config import LearnerConfig
    from pmrobot.world.worldfile import load_world

    learner = LearnerConfig(kind="fitted", fit_every=3, fit_batches=10, fit_batch_size=32, fit_hidden=8, store_capacity=12_000, fit_target_pool=2048)
    cfg = TrainConfig(trials=6, eval_every=3, learner=learner)
    out = compare_learners(load_world(ROOT / "worlds" / "paper.yaml"), cfg, trials=6, robots=(1, 2))
    for arm in ("online", "fitted-store", "fitted-drawn"):
        assert out[arm]["total_s"] > 0 and out[arm]["environment_s"] > 0
    assert out["online"]["refits_s"] == 0 and out["fitted-drawn"]["refits_s"] > 0
    assert set(out["refit_s"]) == {"store", "drawn", "pool"} and set(out["refit_s"]["drawn"]) == {"10000", "12000"}
    split = out["fitted-drawn"]
    assert out["projected_s"]["fitted-drawn"]["4000"] == pytest.approx(projected_run_s(split, out["refit_s"]["drawn"], 3, 12_000, 4000))
    assert out["projected_s"]["fitted-drawn"]["4000"] > out["projected_s"]["fitted-drawn"]["1000"] > 0
    robots = out["robots"]
    assert robots["same_transitions"] and set(robots["transitions_per_s"]) == {"1", "2"} and robots["over_one_robot"]["1"] == 1.0
    assert robots["async_vector_env_steps_per_s"]["2"] > 0
    text = format_learners(out)
    assert "robots side by side" in text and "fit_targets drawn" in text and "AsyncVectorEnv" in text


def test_bench_refuses_to_overwrite_its_out_file_before_measuring(tmp_path):
    existing = tmp_path / "bench.json"
    existing.write_text("mine\n")
    proc = run("bench", "--out", str(existing))
    assert proc.returncode == 1 and "already exists; pass --force" in proc.stderr and "Traceback" not in proc.stderr
    assert existing.read_text() == "mine\n"


def test_numpy_rays_probe_matches_chipmunk(capsys):
    """The probe of beams cast at once in numpy: on every shipped world its distances are Chipmunk's."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("numpy_rays_probe", ROOT / "benchmarks" / "numpy_rays_probe.py")
    probe = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(probe)
    probe.main(poses=20)
    out = capsys.readouterr().out
    assert ": 0 differ from Chipmunk's segment queries" in out and "numpy over the C queries" in out


def test_bench_worlds_splits_a_run_across_worlds(tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text("env: {position_inputs: false, input_distance_m: 10, field_resolution_m: 0.1}\n"
                      "learner: {kind: fitted, fit_every: 3, fit_batches: 5, fit_batch_size: 16, fit_hidden: 8}\neval_every: 3\n")
    proc = subprocess.run([sys.executable, "-m", "pmrobot.cli", "bench", "--worlds", "paper", "gap", "--config", str(config),
                           "--learners", "4", "--json"], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    r = json.loads(proc.stdout)
    assert r["worlds"] == 2 and r["trials"] == 4 and r["fields_s"] > 0
    assert r["total_s"] == pytest.approx(r["environment_s"] + r["refits_s"] + r["acting_s"])
    assert r["refits_s"] > 0 and r["transitions_per_trial"] > 0
    proc = subprocess.run([sys.executable, "-m", "pmrobot.cli", "bench", "--worlds", "paper", "gap"], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 1 and "give --learners" in proc.stderr
