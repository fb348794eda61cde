"""The training loop: the paper's trial schedule, run folders, checkpoints and resume.

Reads top to bottom in the order it runs: cross-check the dynamics, build the environment and the
learner, then trials in the paper's schedule (Fig. 3: energy, hasty, safe in turn; every other
trial of each behaviour is a random-action trial), with greedy evaluations for the learning curves
and atomic checkpoints along the way.
"""

from __future__ import annotations

import csv
import io
import math
import signal
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from .config import TrainConfig, config_to_yaml, load_config
from .env import WorldEnv
from .files import atomic_write, atomic_write_text
from .learner import Learner
from .rewards import OBJECTIVES
from .sensors import input_scale
from .world import World, load_world

METRIC_FIELDS = ("reached", "time_s", "energy", "danger_time_s", "min_danger_distance_m", "collisions", "path_length_m")
TRIAL_FIELDS = ("trial", "behaviour", "random", "steps", *(f"return_{o}" for o in OBJECTIVES), *METRIC_FIELDS)
EVAL_FIELDS = ("trial", "behaviour", "steps", *(f"return_{o}" for o in OBJECTIVES), *METRIC_FIELDS)


class TrainingRefused(Exception):
    """Training cannot start (the dynamics cross-check failed, or the run folder is unusable)."""


def schedule(trial: int) -> tuple[int, bool]:
    """(behaviour index, random-action trial?) of a 0-based trial: E, H, S, E*, H*, S*, E, ..."""
    return trial % len(OBJECTIVES), (trial // len(OBJECTIVES)) % 2 == 1


@dataclass
class Episode:
    """One trial's outcome; the trajectory only when recorded."""

    behaviour: str
    random: bool
    steps: int = 0
    returns: np.ndarray = field(default_factory=lambda: np.zeros(len(OBJECTIVES)))
    reached: bool = False
    time_s: float = 0.0
    energy: float = 0.0
    danger_time_s: float = 0.0
    min_danger_distance_m: float = math.inf
    collisions: int = 0
    path_length_m: float = 0.0
    trajectory: dict | None = None

    def row(self, trial: int, with_random: bool = True) -> dict:
        out = {"trial": trial, "behaviour": self.behaviour}
        if with_random:
            out["random"] = int(self.random)
        out["steps"] = self.steps
        out.update({f"return_{o}": round(float(r), 6) for o, r in zip(OBJECTIVES, self.returns)})
        out.update({name: round(float(getattr(self, name)), 6) for name in METRIC_FIELDS})
        out["reached"] = int(self.reached)
        out["collisions"] = int(self.collisions)
        return out


def run_episode(env: WorldEnv, learner: Learner | None, behaviour: int | None, mode: str, random: bool = False, record: bool = False) -> Episode:
    """One trial. mode 'learn': Steps 1-8 with exploration; 'greedy': the behaviour's argmax, no
    noise, no learning; 'controller': the potential field alone (u_q = 0)."""
    name = OBJECTIVES[behaviour] if behaviour is not None else "potential_field"
    ep = Episode(name, random)
    obs, info = env.reset()
    ep.min_danger_distance_m = info["danger_distance"]
    track = {"t": [0.0], "x": [float(obs[8])], "y": [float(obs[9])], "u_r": [], "u_l": [], "u_cr": [], "u_cl": []} if record else None
    position = (float(obs[8]), float(obs[9]))
    dt = env.config.dt

    def choose(q_grid, reward: float) -> np.ndarray:
        if mode == "controller":
            return np.zeros(2)
        if random:
            return learner.random_action()
        u_opt = learner.greedy(q_grid, behaviour)
        return learner.explore(u_opt, reward) if mode == "learn" else u_opt

    state = learner.state_inputs(obs) if learner is not None else None
    q = learner.q_grid(state) if learner is not None and not random else None
    u_q = choose(q, 0.0)
    while True:
        obs, reward, terminated, truncated, info = env.step(u_q)
        ep.steps += 1
        ep.returns += reward
        ep.energy += info["energy"]
        ep.danger_time_s += dt if info["danger_distance"] == 0.0 else 0.0
        ep.min_danger_distance_m = min(ep.min_danger_distance_m, info["danger_distance"])
        new_position = (float(obs[8]), float(obs[9]))
        ep.path_length_m += math.dist(position, new_position)
        position = new_position
        if record:
            track["t"].append(info["time_s"])
            track["x"].append(new_position[0])
            track["y"].append(new_position[1])
            for key, value in zip(("u_r", "u_l", "u_cr", "u_cl"), (*info["u"], *info["u_c"])):
                track[key].append(value)
        next_state = next_q = None
        if learner is not None:
            next_state = learner.state_inputs(obs)
            next_q = learner.q_grid(next_state)
            if mode == "learn":
                learner.update(state, u_q, reward, next_q.max(dim=1).values, terminated, behaviour)
        if terminated or truncated:
            break
        u_q = choose(next_q, float(reward[behaviour]) if behaviour is not None else 0.0)
        state = next_state
    ep.reached = bool(terminated)
    ep.time_s = info["time_s"]
    ep.collisions = info["collisions"]
    ep.trajectory = {k: np.asarray(v) for k, v in track.items()} if record else None
    return ep


def make_learner(cfg: TrainConfig, env: WorldEnv) -> Learner:
    offset, scale = input_scale(env.world)
    return Learner(cfg.learner, cfg.env.qnet_torque_bound, offset, scale, len(OBJECTIVES), cfg.seed)


def evaluate_greedy(env: WorldEnv, learner: Learner, record: bool = False) -> list[Episode]:
    """Greedy rollouts of every behaviour, then of the potential field alone."""
    episodes = [run_episode(env, learner, b, "greedy", record=record) for b in range(len(OBJECTIVES))]
    episodes.append(run_episode(env, None, None, "controller", record=record))
    return episodes


# -- run folders ------------------------------------------------------------------------------


def _csv_text(rows: list[dict], header: tuple[str, ...]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=header, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def default_run_dir(world: World, cfg: TrainConfig, root: Path = Path("runs")) -> Path:
    """runs/<world>-<recipe>-seed<S>, with -2, -3, ... appended if taken."""
    base = root / f"{world.name}-{cfg.recipe}{'' if cfg.learner.cross_criticism else '-nocc'}-seed{cfg.seed}"
    candidate, n = base, 1
    while candidate.exists():
        n += 1
        candidate = base.with_name(f"{base.name}-{n}")
    return candidate


def _save_checkpoint(run_dir: Path, trial: int, learner: Learner, trials: list[dict], evals: list[dict]) -> None:
    atomic_write_text(run_dir / "metrics.csv", _csv_text(trials, TRIAL_FIELDS))
    atomic_write_text(run_dir / "evals.csv", _csv_text(evals, EVAL_FIELDS))
    state = {"trial": trial, "learner": learner.state_dict(), "trials": trials, "evals": evals}
    atomic_write(run_dir / "checkpoint.pt", lambda tmp: torch.save(state, tmp))


class _StopAtTrialEnd:
    """Ctrl-C during training asks to stop at the end of the running trial.

    A KeyboardInterrupt raised where it falls could land inside pymunk's position or velocity
    callback, where cffi swallows it after the step is half done. So SIGINT only sets a flag, and the
    loop stops at a trial boundary, where the state is whole and can be checkpointed.
    """

    def __init__(self):
        self.asked = False
        self._previous = None

    def __enter__(self):
        try:
            self._previous = signal.signal(signal.SIGINT, self._ask)
        except ValueError:  # not the main thread: no signal handling, Ctrl-C is the caller's
            self._previous = None
        return self

    def _ask(self, signum, frame) -> None:
        self.asked = True

    def __exit__(self, *exc) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)


def save_model(path: Path, learner: Learner) -> None:
    atomic_write(path, lambda tmp: torch.save({"net": learner.net.parameters()}, tmp))


def load_learner(run_dir: Path) -> tuple[TrainConfig, WorldEnv, Learner]:
    """The config, environment and trained learner of a run folder (final model, else last checkpoint)."""
    run_dir = Path(run_dir)
    cfg = load_config(run_dir / "config.yaml")
    env = WorldEnv(load_world(run_dir / "world.yaml"), cfg.env)
    learner = make_learner(cfg, env)
    model = run_dir / "model.pt"
    if model.exists():
        learner.net.load_parameters(torch.load(model, weights_only=False)["net"])
    elif (run_dir / "checkpoint.pt").exists():
        learner.load_state_dict(torch.load(run_dir / "checkpoint.pt", weights_only=False)["learner"])
    else:
        raise TrainingRefused(f"{run_dir} holds no model.pt or checkpoint.pt: not a training run folder")
    return cfg, env, learner


# -- the loop ---------------------------------------------------------------------------------

ProgressFn = Callable[[int, int, Episode, float], None]


def check_dynamics(world: World, cfg: TrainConfig) -> None:
    """Refuse to train if pymunk and the paper's model disagree on this world's robot and terrain."""
    from .crosscheck import format_table, validate_dynamics

    results = validate_dynamics(world, dt=cfg.env.dt, substeps=cfg.env.substeps, adaptive=cfg.env.adaptive_substeps)
    if not all(r.passed for r in results):
        raise TrainingRefused(
            "the dynamics cross-check failed, so training would not learn the paper's robot:\n" + format_table(results)
        )


def train(
    world_path: str | Path | None,
    cfg: TrainConfig | None,
    run_dir: str | Path,
    resume: bool = False,
    progress: ProgressFn | None = None,
    stop_after: int | None = None,
) -> Path:
    """Train into `run_dir` (new; `cfg` None: the defaults) or continue the run there (`resume`;
    `cfg` None: the run's own config). Returns the run folder.

    `stop_after` ends the session after that many trials, as Ctrl-C would (for tests).
    """
    run_dir = Path(run_dir)
    if resume:
        if not (run_dir / "checkpoint.pt").exists():
            raise TrainingRefused(f"{run_dir} has no checkpoint.pt to resume from")
        saved = load_config(run_dir / "config.yaml")
        cfg = saved if cfg is None else cfg
        world = load_world(run_dir / "world.yaml")
    else:
        cfg = cfg or TrainConfig()
        if run_dir.exists() and any(run_dir.iterdir()):
            raise TrainingRefused(f"{run_dir} already exists and is not empty; choose another --out, or --resume {run_dir}")
        world = load_world(world_path)
    check_dynamics(world, cfg)
    torch.set_num_threads(1)
    env = WorldEnv(world, cfg.env)
    learner = make_learner(cfg, env)
    trials: list[dict] = []
    evals: list[dict] = []
    start = 0
    if resume:
        state = torch.load(run_dir / "checkpoint.pt", weights_only=False)
        learner.load_state_dict(state["learner"])
        start, trials, evals = state["trial"], state["trials"], state["evals"]
        if cfg.trials != saved.trials:
            atomic_write_text(run_dir / "config.yaml", config_to_yaml(cfg))
    else:
        run_dir.mkdir(parents=True, exist_ok=True)
        atomic_write_text(run_dir / "config.yaml", config_to_yaml(cfg))
        if world_path is not None:
            atomic_write_text(run_dir / "world.yaml", Path(world_path).read_text(encoding="utf-8"))
        if cfg.eval_every:
            evals += [ep.row(0, with_random=False) for ep in evaluate_greedy(env, learner)[:-1]]

    began, done_here = time.perf_counter(), 0
    with _StopAtTrialEnd() as interrupt:
        for trial in range(start, cfg.trials):
            stopping = stop_after is not None and done_here >= stop_after
            if interrupt.asked or stopping:  # Ctrl-C: keep every finished trial, then stop
                _save_checkpoint(run_dir, trial, learner, trials, evals)
                if stopping:
                    return run_dir
                raise KeyboardInterrupt
            behaviour, random = schedule(trial)
            episode = run_episode(env, learner, behaviour, "learn", random=random)
            trials.append(episode.row(trial + 1))
            done_here += 1
            count = trial + 1
            if cfg.eval_every and (count % cfg.eval_every == 0 or count == cfg.trials):
                evals += [ep.row(count, with_random=False) for ep in evaluate_greedy(env, learner)[:-1]]
            if count % cfg.checkpoint_every == 0 or count == cfg.trials:
                _save_checkpoint(run_dir, count, learner, trials, evals)
            if progress is not None:
                progress(count, cfg.trials, episode, done_here / max(time.perf_counter() - began, 1e-9))
    save_model(run_dir / "model.pt", learner)
    return run_dir
