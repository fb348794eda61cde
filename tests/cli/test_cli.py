"""The command line end to end: exit codes, outputs, and no tracebacks on bad input."""

import json
import subprocess
import sys

import pytest

from pmrobot.cli import main
from pmrobot.world.schema import world_schema
from tests.paths import ROOT, WORLDS


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pmrobot.cli", *args], capture_output=True, text=True, cwd=ROOT)


@pytest.mark.expensive
def test_check_world_on_every_shipped_world():
    proc = run("check-world", *map(str, WORLDS))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.count(": ok: ") == len(WORLDS)


def test_check_world_reports_bad_files_and_exits_1(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nbounds: [[0, 0], [5, 5]]\nstart: {position: [1, 1], heading: 3}\ntarget: {position: [4, 4]}\n")
    proc = run("check-world", str(ROOT / "worlds" / "paper.yaml"), str(bad))
    assert proc.returncode == 1
    assert ": ok: " in proc.stdout
    assert f"{bad}:3:27: start.heading: unknown key 'heading'; did you mean 'heading_deg'?" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_show_world_writes_a_png_and_never_overwrites_unasked(tmp_path):
    out = tmp_path / "paper.png"
    assert main(["show-world", str(ROOT / "worlds" / "paper.yaml"), "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out.write_bytes(b"mine")
    proc = run("show-world", "paper", "-o", str(out))
    assert proc.returncode == 1 and "--force" in proc.stderr
    assert out.read_bytes() == b"mine"
    assert main(["show-world", "paper", "-o", str(out), "--force"]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"


def test_schema_is_json_and_lists_the_loader_keys():
    proc = run("schema")
    assert proc.returncode == 0
    schema = json.loads(proc.stdout)
    assert schema == world_schema()
    assert set(schema["required"]) == {"name", "bounds", "start", "target"}
    assert set(schema["properties"]["regions"]["items"]["properties"]) == {"name", "kind", "polygon", "circle", "torque_scale"}


@pytest.mark.expensive
def test_validate_dynamics_json_and_plot(tmp_path):
    plot = tmp_path / "check.png"
    proc = run("validate-dynamics", "--world", "paper", "--json", "--plot", str(plot))
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["passed"] is True and len(out["scenarios"]) == 17
    assert plot.stat().st_size > 10_000


def test_validate_dynamics_table():
    proc = run("validate-dynamics")
    assert proc.returncode == 0
    assert "16/16 scenarios within tolerance" in proc.stdout


@pytest.mark.parametrize(
    "args,fragment",
    [
        (["validate-dynamics", "--dt", "-1"], "must be a positive number"),
        (["validate-dynamics", "--substeps", "x"], "expected a whole number"),
        (["frobnicate"], "invalid choice"),
        (["show-world", "paper"], "required: -o/--output"),
        (["check-world", "no/such/world.yaml"], "cannot read the file"),
        (["train", "paper", "--seeds", "3-1"], "is not a list of seeds"),
        (["train", "paper", "--seeds", "0-2,1"], "names a seed twice"),
        (["train", "paper", "--seeds", "0-1", "--seed", "3"], "give --seed or --seeds, not both"),
    ],
)
def test_bad_options_exit_1_with_one_line(args, fragment):
    proc = run(*args)
    assert proc.returncode == 1
    assert fragment in proc.stderr
    assert "Traceback" not in proc.stderr


def test_console_script_is_installed():
    proc = subprocess.run(["pmrobot", "--help"], capture_output=True, text=True)
    assert proc.returncode == 0 and "validate-dynamics" in proc.stdout


def test_a_closed_pipe_ends_quietly():
    """The reader is gone before pmrobot writes (as with `| head` on long output): exit 1, no traceback."""
    import os

    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # buffered, as in a user's shell
    proc = subprocess.Popen([sys.executable, "-m", "pmrobot.cli", "schema"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT, env=env)
    proc.stdout.close()
    stderr = proc.stderr.read().decode()
    assert proc.wait() == 1, stderr
    assert "Traceback" not in stderr and "Exception ignored" not in stderr, stderr




def test_train_across_a_world_set_file_and_evaluate_on_worlds_from_the_command_line(tmp_path):
    (tmp_path / "set.yaml").write_text("worlds:\n  - paper\n  - gap\n")
    config = tmp_path / "c.yaml"
    config.write_text("trials: 3\neval_every: 0\nenv: {position_inputs: false, input_distance_m: 10, field_resolution_m: 0.1}\n"
                      "learner: {kind: fitted, fit_every: 3, fit_batches: 5, fit_batch_size: 16, fit_hidden: 8}\n")
    proc = run("train", str(tmp_path / "set.yaml"), "--config", str(config), "--out", str(tmp_path / "run"), "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert "training 3 trials across 2 worlds" in proc.stderr
    proc = run("evaluate", str(tmp_path / "run"), "--worlds", "narrow", "--no-figures")
    assert proc.returncode == 0, proc.stderr
    assert "unseen worlds: 1" in proc.stdout and "narrow" in proc.stdout
    proc = run("evaluate", str(tmp_path / "run"), "--worlds", "narrow", "--tasks", "3")
    assert proc.returncode == 1 and "give it without --world, --tasks" in proc.stderr
    plain = tmp_path / "plain"
    proc = run("train", "paper", "--trials", "1", "--out", str(plain), "--quiet")
    assert proc.returncode == 0, proc.stderr
    proc = run("evaluate", str(plain), "--worlds", "gap", "--no-figures")
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert "would mean something else on 'gap'" in proc.stderr and proc.stderr.count("\n") == 1
    proc = run("train", "paper", "gap", "--trials", "1", "--out", str(tmp_path / "r"), "--quiet")
    assert proc.returncode == 1 and "set env.position_inputs: false" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "r").exists()
