"""Run folders on disk, in one place: what a training run writes, how it is read back, who may write.

A run folder holds `config.yaml`, `world.yaml` (across a set of worlds, the first; `worlds/` holds
them all), `physics.json`, `metrics.csv` and `evals.csv` (text), and
`checkpoint.pt` and `model.pt` (torch files). The torch files are read with `weights_only=True`:
tensors and plain values only, so opening a run folder someone sent can never run code. A file
that holds anything else, is truncated, is not a pmrobot file or was written by a newer format is
refused with `RunFileError`, one line naming the file and what is wrong.

A process claims a run folder with an exclusive lock file (`.lock`, created with O_EXCL, holding
its pid and host) and releases it on exit, so two runs never write one folder. A lock left by a
process that is gone (same host, pid not alive) is stale and taken over; a lock of another host is
reported with how to remove it.

Only `save_*`/`load_*` of the torch files import torch; the CSV readers and `trials_done` do not.
"""

from __future__ import annotations

import csv
import io
import os
import socket
from pathlib import Path

from pmrobot.files.atomic import atomic_write
from pmrobot.world.worldfile import World, load_world

FORMAT = "pmrobot-run"
FORMAT_VERSION = 1
"""written into checkpoint.pt and model.pt; files without it are the same layout from before it existed"""
LOCK_NAME = ".lock"
PHYSICS_NAME = "physics.json"
"""the physics certificate: the dynamics cross-check's figures at the run's settings (text)"""
WORLDS_FOLDER = "worlds"
"""a run folder's copy of every world of a set it trained across, as <place in the set>-<name>.yaml"""


def run_worlds(run_dir: Path) -> list[World]:
    """The worlds a run folder trained on, in the set's order: its worlds/ folder (a run across a
    set), else its world.yaml."""
    folder = Path(run_dir) / WORLDS_FOLDER
    if folder.is_dir():
        return [load_world(p) for p in sorted(folder.glob("*.yaml"))]
    return [load_world(Path(run_dir) / "world.yaml")]
NET_KEYS = ("w1s", "w1a", "b1", "w2")
FITTED_NET_KEY = "fit.out_mean"
AC_NET_KEY = "ac.objectives"


class RunFileError(Exception):
    """A run folder's file cannot be used: the message names the file and what is wrong."""


class TrainingRefused(Exception):
    """Training cannot start (the dynamics cross-check failed, or the run folder is unusable)."""


class RunFolderBusy(Exception):
    """Another live process holds the run folder's lock."""


def untaken(base: Path) -> Path:
    """`base`, or base-2, base-3, ... : the first that does not exist (a new run folder's default name)."""
    candidate, n = base, 1
    while candidate.exists():
        n += 1
        candidate = base.with_name(f"{base.name}-{n}")
    return candidate


# -- text files -------------------------------------------------------------------------------------


def csv_text(rows: list[dict], header: tuple[str, ...]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=header, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def trials_done(run_dir: Path) -> int:
    """Trials recorded in the run's metrics.csv (written with every checkpoint), without torch."""
    path = Path(run_dir) / "metrics.csv"
    if not path.exists():
        return 0
    with open(path, encoding="utf-8") as f:
        return max(0, sum(1 for _ in f) - 1)


# -- torch files ----------------------------------------------------------------------------------


def save_checkpoint(path: Path, trial: int, learner_state: dict, trials: list[dict], evals: list[dict]) -> None:
    import torch

    state = {"format": FORMAT, "version": FORMAT_VERSION, "trial": trial, "learner": learner_state, "trials": trials, "evals": evals}
    atomic_write(path, lambda tmp: torch.save(state, tmp))


def save_model(path: Path, net: dict) -> None:
    import torch

    atomic_write(path, lambda tmp: torch.save({"format": FORMAT, "version": FORMAT_VERSION, "net": net}, tmp))


def save_peer(path: Path, algo: str, policy: dict) -> None:
    """A stock learner's model.pt (`pmrobot.learn.peer`): its algorithm and its policy's weights as tensors."""
    import torch

    atomic_write(path, lambda tmp: torch.save({"format": FORMAT, "version": FORMAT_VERSION, "peer": algo, "policy": dict(policy)}, tmp))


def load_peer_policy(path: Path) -> tuple[str, dict]:
    """(algorithm, the policy's state dict) of a stock learner's model.pt, read weights-only."""
    import torch

    data = _load(path)
    policy = data.get("policy")
    if not isinstance(data.get("peer"), str) or not isinstance(policy, dict) or not all(isinstance(v, torch.Tensor) for v in policy.values()):
        raise RunFileError(f"{path}: not a stock learner's model (no algorithm name and policy tensors)")
    return data["peer"], policy


def _load(path: Path) -> dict:
    import pickle
    import zipfile

    import torch

    try:
        data = torch.load(path, weights_only=True, map_location="cpu")
    except FileNotFoundError:
        raise RunFileError(f"{path}: no such file") from None
    except pickle.UnpicklingError as exc:
        if "Weights only load failed" in str(exc):
            raise RunFileError(
                f"{path}: refused: it holds objects other than tensors and plain values (loading it could run code)"
            ) from None
        raise RunFileError(f"{path}: not a pmrobot file (not a torch archive)") from None
    except (RuntimeError, EOFError, zipfile.BadZipFile, ValueError, OSError) as exc:
        reason = str(exc).splitlines()[0].split(". ")[0] if str(exc) else type(exc).__name__
        raise RunFileError(f"{path}: truncated or corrupt ({reason})") from None
    except Exception:  # torch's legacy reader on bytes that are no torch file at all
        raise RunFileError(f"{path}: not a pmrobot file (not a torch archive)") from None
    if not isinstance(data, dict):
        raise RunFileError(f"{path}: not a pmrobot file (it holds a {type(data).__name__}, not a mapping)")
    if "format" in data and data.get("format") != FORMAT:
        raise RunFileError(f"{path}: not a pmrobot file (format {data.get('format')!r})")
    version = data.get("version", 0)
    if not isinstance(version, int) or version > FORMAT_VERSION:
        raise RunFileError(f"{path}: written by a newer pmrobot (format version {version}; this one reads {FORMAT_VERSION})")
    return data


def _check_net(path: Path, net) -> dict:
    import torch

    fitted = isinstance(net, dict) and (FITTED_NET_KEY in net or AC_NET_KEY in net)  # the fitted learner's net, or the actor-critic's
    if fitted and all(isinstance(v, torch.Tensor) for v in net.values()):
        return net
    if not isinstance(net, dict) or any(not isinstance(net.get(k), torch.Tensor) for k in NET_KEYS):
        raise RunFileError(f"{path}: not a pmrobot file (no Q-net weights {', '.join(NET_KEYS)}, nor a fitted net's)")
    return net


def load_model(path: Path) -> dict:
    """The Q-net weights of a model.pt."""
    return _check_net(path, _load(path).get("net"))


def load_checkpoint(path: Path) -> dict:
    """A checkpoint.pt: trial, learner (net, rng), trials and evals rows."""
    data = _load(path)
    learner = data.get("learner")
    if not isinstance(data.get("trial"), int) or not isinstance(learner, dict) or not isinstance(learner.get("rng"), dict):
        raise RunFileError(f"{path}: not a pmrobot checkpoint (no trial count or learner state)")
    if not isinstance(data.get("trials"), list) or not isinstance(data.get("evals"), list):
        raise RunFileError(f"{path}: not a pmrobot checkpoint (no metrics rows)")
    _check_net(path, learner.get("net"))
    if "target" in learner:
        _check_net(path, learner["target"])
    return data


# -- claiming a folder -------------------------------------------------------------------------------


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class RunLock:
    """An exclusive claim on a run folder (`with RunLock(dir):`); the folder is created if missing."""

    def __init__(self, run_dir: Path):
        self.run_dir = Path(run_dir)
        self.path = self.run_dir / LOCK_NAME
        self.held = False

    def acquire(self) -> RunLock:
        self.run_dir.mkdir(parents=True, exist_ok=True)
        me = f"{os.getpid()} {socket.gethostname()}\n"
        for _ in range(2):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                if self._owner() == (os.getpid(), socket.gethostname()):  # this process holds it already
                    return self
                if self._stale():
                    self.path.unlink(missing_ok=True)
                    continue
                raise RunFolderBusy(self._busy_message()) from None
            with os.fdopen(fd, "w") as f:
                f.write(me)
            self.held = True
            return self
        raise RunFolderBusy(self._busy_message())

    def _owner(self) -> tuple[int | None, str]:
        try:
            pid, _, host = self.path.read_text(encoding="utf-8").strip().partition(" ")
            return int(pid), host
        except (OSError, ValueError):
            return None, ""

    def _stale(self) -> bool:
        pid, host = self._owner()
        return pid is not None and host == socket.gethostname() and not _alive(pid)

    def _busy_message(self) -> str:
        pid, host = self._owner()
        who = f"process {pid} on {host}" if pid is not None else "another process"
        return f"{self.run_dir} is in use by {who} ({self.path}); if no such process runs, delete that file"

    def release(self) -> None:
        if self.held:
            self.path.unlink(missing_ok=True)
            self.held = False

    def __enter__(self) -> RunLock:
        return self.acquire() if not self.held else self

    def __exit__(self, *exc) -> None:
        self.release()
