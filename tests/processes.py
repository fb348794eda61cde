"""`pmrobot train` in a process of its own, for the tests that stop it with a signal."""

import subprocess
import sys
import time
from pathlib import Path

from tests.paths import ROOT


def training_with_a_checkpoint(tmp_path: Path, config_text: str, world: str = "paper") -> tuple[subprocess.Popen, Path]:
    """Start `pmrobot train WORLD` on `config_text` into tmp_path/run and return (the process, the run
    folder) once its first checkpoint is written (or after 60 s), half a second into the next trials."""
    config = tmp_path / "c.yaml"
    config.write_text(config_text)
    run = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "pmrobot.cli", "train", world, "--config", str(config), "--out", str(run), "--quiet"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    deadline = time.time() + 60
    while not (run / "checkpoint.pt").exists() and time.time() < deadline:
        time.sleep(0.2)
    time.sleep(0.5)
    return proc, run
