"""Run folders that are not what we expect: crafted, truncated, foreign or newer files, SIGTERM, and
two processes on one folder (real subprocesses, as a scheduler or a second terminal would start them)."""

import os
import signal
import socket
import subprocess
import sys
import time

import pytest
import torch

from pmrobot.learn.config import TrainConfig
from pmrobot.learn.runfolder import LOCK_NAME, RunFileError, RunFolderBusy, RunLock, load_checkpoint, load_model, read_csv
from pmrobot.learn.training import train
from tests.paths import ROOT
from tests.processes import training_with_a_checkpoint

PAPER = str(ROOT / "worlds" / "paper.yaml")
TINY = TrainConfig(trials=3, eval_every=0, checkpoint_every=2)


def cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "pmrobot.cli", *args], capture_output=True, text=True, cwd=ROOT, **kw)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    return train(PAPER, TINY, tmp_path_factory.mktemp("runs") / "run")


def copy_run(trained, tmp_path):
    import shutil

    return shutil.copytree(trained, tmp_path / "copy")


class WritesAFile:
    """Unpickled, this would create `path`: what a crafted model.pt could do instead."""

    def __init__(self, path):
        self.path = str(path)

    def __reduce__(self):
        return (open, (self.path, "w"))


def test_a_crafted_model_runs_no_code(trained, tmp_path):
    run = copy_run(trained, tmp_path)
    marker = tmp_path / "ran-code"
    torch.save({"net": WritesAFile(marker)}, run / "model.pt")
    proc = cli("evaluate", str(run), "--no-figures")
    assert proc.returncode == 1 and not marker.exists(), proc.stderr
    assert "model.pt: refused: it holds objects other than tensors" in proc.stderr and "Traceback" not in proc.stderr
    torch.save({"trial": 2, "learner": WritesAFile(marker), "trials": [], "evals": []}, run / "checkpoint.pt")
    (run / "model.pt").unlink()
    proc = cli("train", "--resume", str(run), "--quiet")
    assert proc.returncode == 1 and not marker.exists(), proc.stderr
    assert "checkpoint.pt: refused" in proc.stderr


@pytest.mark.parametrize(
    "name, damage, message",
    [
        ("model.pt", lambda p: p.write_bytes(p.read_bytes()[: len(p.read_bytes()) // 2]), "truncated or corrupt"),
        ("model.pt", lambda p: torch.save({"weights": torch.zeros(3)}, p), "not a pmrobot file (no Q-net weights"),
        ("model.pt", lambda p: p.write_bytes(b"hello, not a model"), "not a pmrobot file"),
        ("model.pt", lambda p: torch.save({"format": "pmrobot-run", "version": 99, "net": {}}, p), "written by a newer pmrobot"),
        ("model.pt", lambda p: torch.save({"net": {k: torch.zeros(2) for k in ("w1s", "w1a", "b1", "w2")}}, p), "does not fit"),
        ("checkpoint.pt", lambda p: p.write_bytes(p.read_bytes()[:100]), "truncated or corrupt"),
        ("checkpoint.pt", lambda p: torch.save([1, 2, 3], p), "not a pmrobot file (it holds a list"),
        ("checkpoint.pt", lambda p: torch.save({"trial": 2}, p), "not a pmrobot checkpoint"),
    ],
    ids=["model-truncated", "model-foreign", "model-text", "model-newer", "model-shapes", "checkpoint-truncated", "checkpoint-list", "checkpoint-partial"],
)
def test_a_damaged_file_is_one_line_naming_it(trained, tmp_path, name, damage, message):
    run = copy_run(trained, tmp_path)
    damage(run / name)
    if name == "model.pt":
        proc = cli("evaluate", str(run), "--no-figures")
    else:
        (run / "model.pt").unlink()
        proc = cli("train", "--resume", str(run), "--quiet")
    assert proc.returncode == 1, proc.stderr
    lines = [line for line in proc.stderr.strip().splitlines() if not line.startswith("training ")]
    assert len(lines) == 1 and name in lines[0] and message in lines[0], proc.stderr


def test_files_written_now_and_before_the_format_key_load(trained, tmp_path):
    net = load_model(trained / "model.pt")
    assert set(net) == {"w1s", "w1a", "b1", "w2"}
    assert load_checkpoint(trained / "checkpoint.pt")["trial"] == 3
    old = tmp_path / "old.pt"  # the layout of run folders from before the format key
    torch.save({"net": net}, old)
    assert load_model(old)["w2"].equal(net["w2"])
    with pytest.raises(RunFileError, match="no such file"):
        load_model(tmp_path / "missing.pt")


@pytest.mark.expensive
def test_sigterm_checkpoints_like_ctrl_c(tmp_path):
    # the 1 s checkpoint, not the 1000-trial one
    proc, run = training_with_a_checkpoint(tmp_path, "trials: 400\ncheckpoint_every: 1000\ncheckpoint_every_s: 1.0\neval_every: 0\n", PAPER)
    assert (run / "checkpoint.pt").exists(), "a checkpoint on the time interval"
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143 and "Traceback" not in err, err  # 128 + SIGTERM, as shells report it
    assert "SIGTERM: stopping at the end of this trial" in err, err
    state = load_checkpoint(run / "checkpoint.pt")
    assert 0 < state["trial"] < 400 and len(read_csv(run / "metrics.csv")) == state["trial"]
    assert not (run / LOCK_NAME).exists(), "the lock is released"


@pytest.mark.expensive
def test_two_trainings_into_one_folder_one_is_refused(tmp_path):
    run = tmp_path / "run"
    config = tmp_path / "c.yaml"
    config.write_text("trials: 60\neval_every: 0\n")
    args = [sys.executable, "-m", "pmrobot.cli", "train", PAPER, "--config", str(config), "--out", str(run), "--quiet"]
    first = subprocess.Popen([*args, "--seed", "0"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not (run / LOCK_NAME).exists() and time.time() < deadline:
        time.sleep(0.05)
    second = subprocess.run([*args, "--seed", "1"], cwd=ROOT, capture_output=True, text=True)
    _, err = first.communicate(timeout=120)
    assert first.returncode == 0, err
    assert second.returncode == 1 and "is in use by process" in second.stderr and "Traceback" not in second.stderr, second.stderr
    assert "seed: 0" in (run / "config.yaml").read_text()
    third = cli("train", PAPER, "--config", str(config), "--out", str(run), "--quiet")
    assert third.returncode == 1 and "already exists and is not empty" in third.stderr


def test_a_stale_lock_is_taken_over_and_a_live_one_refused(tmp_path):
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    run = tmp_path / "run"
    run.mkdir()
    (run / LOCK_NAME).write_text(f"{gone.pid} {socket.gethostname()}\n")
    with RunLock(run) as lock:
        assert lock.held and (run / LOCK_NAME).read_text().startswith(f"{os.getpid()} ")
    assert not (run / LOCK_NAME).exists()
    (run / LOCK_NAME).write_text(f"{os.getppid()} {socket.gethostname()}\n")  # alive: our parent
    with pytest.raises(RunFolderBusy, match="delete that file"):
        RunLock(run).acquire()
    (run / LOCK_NAME).write_text("1234 some-other-host\n")  # another host: never guessed stale
    with pytest.raises(RunFolderBusy, match="some-other-host"):
        RunLock(run).acquire()


@pytest.mark.expensive
def test_two_sweeps_on_one_folder_split_the_cells(tmp_path):
    (tmp_path / "cfg.yaml").write_text("trials: 20\neval_every: 10\n")
    sweep = tmp_path / "s.yaml"
    sweep.write_text(f"name: s\nworlds: [{PAPER}]\nconfigs: [cfg.yaml]\nseeds: 0-3\n")
    out = tmp_path / "out"
    command = [sys.executable, "-m", "pmrobot.cli", "sweep", str(sweep), "--out", str(out), "--workers", "1"]
    procs = [subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    logs = [p.communicate(timeout=300)[1] for p in procs]
    assert all(p.returncode == 0 for p in procs), logs
    trained = [line.split("]")[1].split(":")[0].strip() for log in logs for line in log.splitlines() if "done in" in line]
    assert sorted(trained) == sorted(set(trained)), f"a cell trained twice: {logs}"
    cells = sorted((out / "cells").iterdir())
    assert len(cells) == 4 and all((c / "model.pt").exists() and len(read_csv(c / "metrics.csv")) == 20 for c in cells)
    assert not list(out.glob(f"cells/*/{LOCK_NAME}"))
