"""Sweeps: the sweep file's checks, cells run once and skipped after, a stopped cell resumed, a failed
cell reported, Ray equal to the local pool, and the report."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pmrobot.experiments.campaigns.sweep import run_sweep
from pmrobot.experiments.campaigns.sweepfile import SweepError, load_sweep
from pmrobot.learn.config import load_config
from pmrobot.learn.training import train
from tests.paths import ROOT

SWEEP = """\
name: tiny
worlds: [{world}]
configs: [tiny.yaml]
seeds: 0-1
grid:
  learner.cross_criticism: [true, false]
"""


@pytest.fixture
def sweep_file(tmp_path):
    (tmp_path / "tiny.yaml").write_text("trials: 4\neval_every: 2\ncheckpoint_every: 2\n")
    path = tmp_path / "tiny-sweep.yaml"
    path.write_text(SWEEP.format(world=ROOT / "worlds" / "paper.yaml"))
    return path


def _quiet(message: str) -> None:
    pass


def _metrics(out):
    return {p.name: (p / "metrics.csv").read_text() + (p / "evals.csv").read_text() for p in sorted((out / "cells").iterdir())}


def test_cells_are_the_grid_times_the_seeds(sweep_file):
    sweep = load_sweep(sweep_file)
    assert [c.name for c in sweep.cells] == [
        "paper-tiny-cross_criticism=true-seed0",
        "paper-tiny-cross_criticism=true-seed1",
        "paper-tiny-cross_criticism=false-seed0",
        "paper-tiny-cross_criticism=false-seed1",
    ]
    assert [c.config.learner.cross_criticism for c in sweep.cells] == [True, True, False, False]
    assert [c.config.seed for c in sweep.cells] == [0, 1, 0, 1]
    assert all(c.config.trials == 4 for c in sweep.cells)


def test_sweep_file_problems_have_line_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nworlds: [no/such.yaml]\nseeds: 3-1\ngrid:\n  learner.crosscriticism: [true]\n  learner.lr: [fast]\ncolour: red\n")
    with pytest.raises(SweepError) as caught:
        load_sweep(bad)
    text = "\n".join(map(str, caught.value.problems))
    assert f"{bad}:2:10: worlds[0]: no/such.yaml: cannot read the file" in text
    assert f"{bad}:3:8: seeds: '3-1' is not a list of seeds" in text
    assert f"{bad}:5:28: grid.learner.crosscriticism[0]: unknown key 'crosscriticism'; did you mean 'cross_criticism'?" in text
    assert f"{bad}:6:16: grid.learner.lr[0]: expected a number, got the text 'fast'" in text
    assert f"{bad}:7:1: colour: unknown key 'colour'" in text
    proc = subprocess.run([sys.executable, "-m", "pmrobot.cli", "sweep", str(bad)], capture_output=True, text=True)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr and "unknown key 'colour'" in proc.stderr


def test_a_grid_key_may_depend_on_an_earlier_one(tmp_path):
    """env.standby_power needs env.energy_measure: electrical: given after it in the grid, it loads; on
    its own, or where a combination breaks the rule, the file's problem names the key."""
    world = ROOT / "worlds" / "paper.yaml"
    good = tmp_path / "good.yaml"
    good.write_text(f"name: s\nworlds: [{world}]\nseeds: [0]\ngrid:\n  env.energy_measure: [electrical]\n  env.standby_power: [30.0]\n")
    (cell,) = load_sweep(good).cells
    assert (cell.config.env.energy_measure, cell.config.env.standby_power) == ("electrical", 30.0)
    for grid, fragment in [
        ("  env.standby_power: [30.0]\n", "grid.env.standby_power[0]: counts only in joules"),
        ("  env.energy_measure: [electrical, torque]\n  env.standby_power: [30.0]\n", "grid: defaults with {'env.energy_measure': 'torque', 'env.standby_power': 30.0}: counts only in joules"),
    ]:
        bad = tmp_path / "bad.yaml"
        bad.write_text(f"name: s\nworlds: [{world}]\nseeds: [0]\ngrid:\n{grid}")
        with pytest.raises(SweepError) as caught:
            load_sweep(bad)
        assert fragment in "\n".join(map(str, caught.value.problems))


@pytest.mark.parametrize(
    "text,fragment",
    [
        ("name: x\nworlds: [W]\nseeds: [0]\ngrid: 5\n", "4:7: grid: expected a mapping, got the number 5"),
        ("name: x\nworlds: [W]\nseeds: [0]\ngrid:\n  learner.lr: 0.1\n", "5:15: grid.learner.lr: expected a list"),
        ("name: x\nworlds: []\nseeds: [0, 0]\n", "seeds must be distinct"),
        ("worlds: [W]\nseeds: [0]\ngrid:\n  seed: [1]\n", "give seeds with the sweep file's own 'seeds' key"),
        ("- a\n- b\n", "expected a mapping"),
        ("name: x\nworlds: [W]\nseeds: [0]\ntrials: 1.5\n", "expected a whole number"),
    ],
)
def test_bad_sweep_files_get_one_message_per_problem(tmp_path, text, fragment):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("W", str(ROOT / "worlds" / "paper.yaml")))
    proc = subprocess.run([sys.executable, "-m", "pmrobot.cli", "sweep", str(bad)], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert fragment in proc.stderr, proc.stderr


def test_a_sweep_runs_each_cell_once_and_resumes_a_stopped_one(sweep_file, tmp_path):
    out = tmp_path / "out"
    status = run_sweep(load_sweep(sweep_file), out, workers=2, log=_quiet)
    assert [r["status"] for r in status.values()] == ["done"] * 4
    first = _metrics(out)
    again = run_sweep(load_sweep(sweep_file), out, log=_quiet)
    assert [r["status"] for r in again.values()] == ["skipped"] * 4
    # A cell stopped after 2 of its 4 trials (as Ctrl-C leaves it) and one never started.
    sweep = load_sweep(sweep_file)
    stopped, missing = sweep.cells[1], sweep.cells[2]
    shutil.rmtree(out / "cells" / stopped.name)
    shutil.rmtree(out / "cells" / missing.name)
    train(stopped.world, stopped.config, out / "cells" / stopped.name, stop_after=2)
    listed = subprocess.run(
        [sys.executable, "-m", "pmrobot.cli", "sweep", str(sweep_file), "--out", str(out), "--list"], capture_output=True, text=True, cwd=ROOT
    )
    assert listed.returncode == 0, listed.stderr
    assert listed.stdout.splitlines() == [
        f"{sweep.cells[0].name}: complete",
        f"{stopped.name}: stopped at trial 2 of 4",
        f"{missing.name}: not started",
        f"{sweep.cells[3].name}: complete",
    ]
    third = run_sweep(sweep, out, log=_quiet)
    assert [r["status"] for r in third.values()] == ["skipped", "done", "done", "skipped"]
    assert _metrics(out) == first


def test_a_failed_cell_is_reported_and_the_others_finish(sweep_file, tmp_path):
    out = tmp_path / "out"
    sweep = load_sweep(sweep_file)
    blocked = out / "cells" / sweep.cells[0].name
    blocked.mkdir(parents=True)
    (blocked / "notes.txt").write_text("mine")
    proc = subprocess.run(
        [sys.executable, "-m", "pmrobot.cli", "sweep", str(sweep_file), "--out", str(out)], capture_output=True, text=True, cwd=ROOT
    )
    assert proc.returncode == 1, proc.stderr
    assert "3 run, 0 already complete, 1 failed" in proc.stdout
    assert f"{sweep.cells[0].name}: FAILED: " in proc.stderr and "notes.txt" in proc.stderr
    assert (blocked / "notes.txt").read_text() == "mine", "a file the user put there is left alone"
    status = json.loads((out / "status.json").read_text())
    assert status[sweep.cells[0].name]["status"] == "failed"


@pytest.mark.expensive
def test_report_writes_the_ablation_table_and_figures(sweep_file, tmp_path):
    out = tmp_path / "out"
    run_sweep(load_sweep(sweep_file), out, workers=2, log=_quiet)
    proc = subprocess.run([sys.executable, "-m", "pmrobot.cli", "report", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    text = (out / "report.md").read_text()
    assert "| paper-tiny-cross_criticism=true | 2 |" in text and "| paper-tiny-cross_criticism=false | 2 |" in text
    assert "trials to threshold" in text and "seeds where it holds" in text
    for name in ("curves-paper-tiny.png", "thresholds-paper-tiny.png"):
        assert (out / name).read_bytes()[:4] == b"\x89PNG"
    proc = subprocess.run([sys.executable, "-m", "pmrobot.cli", "report", str(tmp_path)], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 1 and "not a sweep folder" in proc.stderr and "Traceback" not in proc.stderr
    assert "## The paper's claims per arm" in text and "| paper-tiny-cross_criticism=true | 2 |" in text.split("### Ablation")[0]


@pytest.mark.expensive
def test_report_compare_and_list_do_not_load_torch(sweep_file, tmp_path):
    """Reading CSV and JSON needs no torch: report, compare and sweep --list run without importing it."""
    out = tmp_path / "out"
    run_sweep(load_sweep(sweep_file), out, workers=2, log=_quiet)
    cell = next((out / "cells").iterdir())
    script = (
        "import sys; from pmrobot.cli import main\n"
        f"codes = [main(['report', {str(out)!r}]), main(['sweep', {str(sweep_file)!r}, '--out', {str(out)!r}, '--list']),"
        f" main(['compare', {str(cell)!r}])]\n"
        "assert codes == [0, 0, 0], codes\n"
        "assert 'torch' not in sys.modules, 'torch was imported'\n"
    )
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr


@pytest.mark.expensive
def test_ray_backend_gives_the_local_pools_metrics(sweep_file, tmp_path):
    pytest.importorskip("ray", reason="ray is not installed (pip install -e '.[ray]')")
    local, remote = tmp_path / "local", tmp_path / "ray"
    run_sweep(load_sweep(sweep_file), local, workers=2, log=_quiet)
    status = run_sweep(load_sweep(sweep_file), remote, backend="ray", log=_quiet)
    assert [r["status"] for r in status.values()] == ["done"] * 4
    assert _metrics(local) == _metrics(remote)


def _ctrl_c_sweep(tmp_path, cfg: str, world: str, seeds: str, workers: int, once: str, sigterm: bool = False) -> tuple:
    """Start `pmrobot sweep` in its own process group, send Ctrl-C to the group once a file matching
    `once` appears under the output (`sigterm`: SIGTERM to the sweep process alone, as `kill` sends
    it), and return (the process, its stderr, the output folder)."""
    import os
    import signal
    import time

    (tmp_path / "cfg.yaml").write_text(cfg)
    sweep_file = tmp_path / "s.yaml"
    sweep_file.write_text(f"name: s\nworlds: [{ROOT / 'worlds' / world}]\nconfigs: [cfg.yaml]\nseeds: [{seeds}]\n")
    out = tmp_path / "out"
    command = [sys.executable, "-m", "pmrobot.cli", "sweep", str(sweep_file), "--out", str(out), "--workers", str(workers)]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT, start_new_session=True)
    deadline = time.time() + 120
    while not list(out.glob(once)) and time.time() < deadline:
        time.sleep(0.05)
    if sigterm:
        os.kill(proc.pid, signal.SIGTERM)
    else:
        os.killpg(proc.pid, signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    return proc, stderr, out, command, sweep_file


@pytest.mark.expensive
def test_ctrl_c_stops_a_sweep_and_the_same_command_finishes_it(tmp_path):
    """Ctrl-C (SIGINT to the whole process group, as a terminal sends it) while cells are training:
    exit 130, the running cells checkpoint; running the command again finishes only what is missing,
    with the figures of an uninterrupted sweep."""
    proc, stderr, out, command, sweep_file = _ctrl_c_sweep(
        tmp_path, "trials: 60\neval_every: 10\ncheckpoint_every: 5\n", "paper.yaml", "0, 1", 2, "cells/*/checkpoint.pt"
    )
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "run the same command again" in stderr
    assert not all((p / "model.pt").exists() for p in (out / "cells").iterdir()), "stopped before the end"
    again = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
    assert again.returncode == 0, again.stderr
    whole = tmp_path / "whole"
    run_sweep(load_sweep(sweep_file), whole, log=_quiet)
    assert _metrics(out) == _metrics(whole)


@pytest.mark.expensive
@pytest.mark.skipif(not Path("/proc/self/cmdline").exists(), reason="lists processes through /proc")
def test_sigterm_to_the_sweep_alone_stops_its_workers_too(tmp_path):
    """SIGTERM to the sweep process only (`kill PID`, a scheduler's stop) while cells train: the
    workers checkpoint and end with it (they used to train on, orphaned), and the command finishes the rest."""
    import time

    proc, stderr, out, command, sweep_file = _ctrl_c_sweep(
        tmp_path, "trials: 60\neval_every: 10\ncheckpoint_every: 5\n", "paper.yaml", "0, 1", 2, "cells/*/checkpoint.pt", sigterm=True
    )
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "run the same command again" in stderr

    def survivors() -> list[str]:
        found = []
        for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
            try:
                if str(sweep_file).encode() in cmdline.read_bytes():
                    found.append(cmdline.parent.name)
            except OSError:  # the process ended while listed
                pass
        return found

    deadline = time.time() + 10
    while survivors() and time.time() < deadline:
        time.sleep(0.1)
    assert survivors() == [], "a worker outlived the stopped sweep"
    assert not all((p / "model.pt").exists() for p in (out / "cells").iterdir()), "stopped before the end"
    again = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
    assert again.returncode == 0, again.stderr
    assert all((p / "evaluation.json").exists() for p in (out / "cells").iterdir())


@pytest.mark.expensive
def test_ctrl_c_stops_a_cell_while_it_evaluates(tmp_path):
    """Ctrl-C after a cell's training, while it evaluates (the best constants take a while on the
    large map): the sweep stops without waiting for the evaluation, which is left to the next run."""
    proc, stderr, out, _, _ = _ctrl_c_sweep(tmp_path, "trials: 2\neval_every: 0\ncheckpoint_every: 1\n", "large.yaml", "0", 1, "cells/*/model.pt")
    assert proc.returncode == 130 and "Traceback" not in stderr, stderr
    assert not list(out.glob("cells/*/evaluation.json")), "the evaluation ran to its end after Ctrl-C"


@pytest.mark.expensive
def test_ctrl_c_does_not_start_the_cells_already_queued(tmp_path):
    """One worker, four cells: the pool hands the worker its next cell before the first ends. After
    Ctrl-C that queued cell must not start (it used to train in full, minutes after the stop)."""
    proc, stderr, out, _, _ = _ctrl_c_sweep(tmp_path, "trials: 400\neval_every: 0\ncheckpoint_every: 5\n", "paper.yaml", "0, 1, 2, 3", 1, "cells/*/checkpoint.pt")
    assert proc.returncode == 130 and "Traceback" not in stderr, stderr
    started = [p.name for p in (out / "cells").iterdir() if (p / "config.yaml").exists()]
    assert started == ["paper-cfg-seed0"], started


def test_a_cell_of_another_configuration_is_not_reused(sweep_file, tmp_path):
    out = tmp_path / "out"
    run_sweep(load_sweep(sweep_file), out, workers=2, log=_quiet)
    (tmp_path / "tiny.yaml").write_text("trials: 5\neval_every: 2\ncheckpoint_every: 2\n")  # the sweep changed
    status = run_sweep(load_sweep(sweep_file), out, workers=2, log=_quiet)
    assert all(r["status"] == "failed" and "another configuration" in r["error"] for r in status.values())


def test_any_sweep_document_loads_or_raises_sweep_error(tmp_path_factory):
    """Random documents built from the sweep file's keys and odd values: never a traceback."""
    import yaml
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    world = str(ROOT / "worlds" / "paper.yaml")
    values = st.one_of(
        st.none(), st.booleans(), st.integers(-3, 12), st.floats(allow_nan=True), st.text(max_size=6),
        st.just(world), st.just("0-3"), st.just("3-1"), st.lists(st.one_of(st.integers(-1, 3), st.just(world), st.text(max_size=3)), max_size=3),
        st.dictionaries(st.sampled_from(["learner.lr", "learner.cross_criticism", "env.dt", "rewards.recipe", "bogus", "seed"]),
                        st.lists(st.one_of(st.booleans(), st.floats(-1, 1), st.text(max_size=4)), max_size=3), max_size=3),
    )
    documents = st.dictionaries(st.sampled_from(["name", "worlds", "configs", "seeds", "trials", "grid", "extra"]), values, max_size=6)
    folder = tmp_path_factory.mktemp("fuzz")

    @settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(documents)
    def check(document):
        path = folder / "s.yaml"
        path.write_text(yaml.safe_dump(document))
        try:
            sweep = load_sweep(path)
        except SweepError as exc:
            assert exc.problems and all(p.line >= 1 for p in exc.problems)
        else:
            assert all(c.config.seed >= 0 for c in sweep.cells)

    check()


def test_the_shipped_ablation_sweep_is_ten_seeds_per_arm():
    from pmrobot.experiments.campaigns.sweepfile import load_sweep

    sweep = load_sweep(ROOT / "train" / "studies" / "ablation" / "ablation.yaml")
    arms = {c.arm for c in sweep.cells}
    assert len(arms) == 4 and len(sweep.cells) == 40
    assert {c.config.recipe for c in sweep.cells} == {"paper", "aligned"}
    assert {c.config.learner.cross_criticism for c in sweep.cells} == {True, False}


@pytest.mark.parametrize("path", sorted((ROOT / "train" / "studies").glob("*/*.yaml")), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_every_study_file_loads(path):
    """A study's sweep files load from their folder (worlds and configs relative to it), and so do its configs."""
    if "\nconfigs:" in path.read_text(encoding="utf-8"):
        assert load_sweep(path).cells
    else:
        load_config(path)


def test_a_sweep_trains_across_a_world_set_and_reports_the_worlds_it_never_saw(tmp_path):
    (tmp_path / "set.yaml").write_text("worlds:\n  - paper\n  - gap\n")
    (tmp_path / "general.yaml").write_text(
        "trials: 3\neval_every: 3\ncheckpoint_every: 3\nenv: {position_inputs: false, input_distance_m: 10, field_resolution_m: 0.1}\n"
        "learner: {kind: fitted, fit_every: 3, fit_batches: 5, fit_batch_size: 16, fit_hidden: 8}\n")
    path = tmp_path / "sweep.yaml"
    path.write_text("name: across\nworlds: [set.yaml]\nconfigs: [general.yaml]\nseeds: [0]\nevaluate_worlds: [narrow, set.yaml]\n")
    sweep = load_sweep(path)
    assert [c.arm for c in sweep.cells] == ["set-general"] and len(sweep.cells[0].evaluate_worlds) == 3
    out = tmp_path / "out"
    status = run_sweep(sweep, out, log=_quiet)
    assert [r["status"] for r in status.values()] == ["done"]
    run = out / "cells" / sweep.cells[0].name
    assert sorted(p.name for p in (run / "worlds").iterdir()) == ["0000-paper.yaml", "0001-gap.yaml"]
    result = json.loads((run / "evaluation-worlds-unseen.json").read_text())
    assert [(e["world"], e["trained_on"]) for e in result["worlds"]] == [("narrow", False), ("paper", True), ("gap", True)]
    assert [r["status"] for r in run_sweep(load_sweep(path), out, log=_quiet).values()] == ["skipped"]
    proc = subprocess.run([sys.executable, "-m", "pmrobot.cli", "report", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    text = (out / "report.md").read_text()
    assert "## Worlds never trained on, per arm" in text and "| set-general | unseen | 1 | " in text
    path.write_text("name: across\nworlds: [set.yaml]\nseeds: [0]\nevaluate_worlds: [nowhere.yaml]\n")
    with pytest.raises(SweepError, match="evaluate_worlds"):
        load_sweep(path)
