"""The training loop: the paper's trial schedule, run folders, checkpoints and resume.

Reads top to bottom: episodes (`run_programs` steps one or more seeds side by side, each in its own
environment, through one batched learner; `run_episode` is one seed's one episode), then run
folders and checkpoints, then training (`train_seeds`; `train` for one seed): cross-check the
dynamics, build the environments and the learner, then each seed's trials in the paper's schedule
(Fig. 3: energy, hasty, safe in turn; every other trial of each behaviour is a random-action trial),
with greedy evaluations for the learning curves and atomic checkpoints along the way.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import signal
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from .config import TrainConfig, config_to_yaml, load_config
from .env import FIELD_BEARINGS, WorldEnv
from .files import atomic_write_text
from .learner import Learner
from .rewards import OBJECTIVES
from .runfolder import (
    LOCK_NAME,
    RunFileError,
    RunLock,
    TrainingRefused,
    csv_text,
    load_checkpoint,
    load_model,
    save_checkpoint,
    save_model,
)
from .sensors import input_scale
from .world import World, load_world

METRIC_FIELDS = ("reached", "time_s", "energy", "danger_time_s", "min_danger_distance_m", "collisions", "path_length_m")
TRIAL_FIELDS = ("trial", "behaviour", "random", "steps", *(f"return_{o}" for o in OBJECTIVES), *METRIC_FIELDS)
EVAL_FIELDS = ("trial", "behaviour", "steps", *(f"return_{o}" for o in OBJECTIVES), *METRIC_FIELDS)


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


@dataclass(frozen=True)
class EpisodeSpec:
    """What to run: behaviour index (None: the potential field alone) and mode — 'learn': Steps 1-8
    with exploration (`random`: uniform random torques instead); 'greedy': the behaviour's argmax,
    no noise, no learning; 'controller': the potential field alone (u_q = 0)."""

    behaviour: int | None
    mode: str
    random: bool = False
    record: bool = False


class _Rollout:
    """One seed's running episode: its spec, the Episode being filled, and the last observation."""

    def __init__(self, env: WorldEnv, spec: EpisodeSpec):
        self.env, self.spec = env, spec
        self.episode = Episode(OBJECTIVES[spec.behaviour] if spec.behaviour is not None else "potential_field", spec.random)
        self.obs, info = env.reset()
        self.episode.min_danger_distance_m = info["danger_distance"]
        self.position = (float(self.obs[8]), float(self.obs[9]))
        self.track = {"t": [0.0], "x": [self.position[0]], "y": [self.position[1]], "u_r": [], "u_l": [], "u_cr": [], "u_cl": []} if spec.record else None

    def add(self, obs: np.ndarray, reward: np.ndarray, info: dict) -> None:
        ep = self.episode
        ep.steps += 1
        ep.returns += reward
        ep.energy += info["energy"]
        ep.danger_time_s += self.env.config.dt if info["danger_distance"] == 0.0 else 0.0
        ep.min_danger_distance_m = min(ep.min_danger_distance_m, info["danger_distance"])
        position = (float(obs[8]), float(obs[9]))
        ep.path_length_m += math.dist(self.position, position)
        self.position, self.obs = position, obs
        if self.track is not None:
            track = self.track
            track["t"].append(info["time_s"])
            track["x"].append(position[0])
            track["y"].append(position[1])
            for key, value in zip(("u_r", "u_l", "u_cr", "u_cl"), (*info["u"], *info["u_c"])):
                track[key].append(value)

    def finish(self, terminated: bool, info: dict) -> Episode:
        ep = self.episode
        ep.reached = bool(terminated)
        ep.time_s = info["time_s"]
        ep.collisions = info["collisions"]
        ep.trajectory = {k: np.asarray(v) for k, v in self.track.items()} if self.track is not None else None
        return ep


def run_programs(envs: list[WorldEnv], learner: Learner | None, programs: list) -> None:
    """Run seeds side by side: seed i steps `envs[i]` and learns in the learner's seed i.

    `programs[i]` is a generator that yields the EpisodeSpec to run next and is sent each finished
    Episode; a seed stops when its program ends. All seeds' Q-nets are evaluated and updated in one
    batched step; each seed's computation is the one it would do alone.
    """
    seeds = len(envs)
    rollouts: list[_Rollout | None] = [None] * seeds
    u_q = np.zeros((seeds, 2))
    obs = np.zeros((seeds, envs[0].observation_space.shape[0]), dtype=np.float32)

    def choose(i: int, q: np.ndarray | None, reward: float) -> np.ndarray:
        spec = rollouts[i].spec
        if spec.mode == "controller":
            return np.zeros(2)
        if spec.random:
            return learner.random_action(i)
        u_opt = learner.greedy(q[i], spec.behaviour)
        return learner.explore(u_opt, reward, i) if spec.mode == "learn" else u_opt

    def start(i: int, result: Episode | None) -> bool:
        """Begin seed i's next episode; False when its program has ended."""
        try:
            spec = next(programs[i]) if result is None else programs[i].send(result)
        except StopIteration:
            rollouts[i] = None
            return False
        rollouts[i] = _Rollout(envs[i], spec)
        obs[i] = rollouts[i].obs
        return True

    def first_actions(started: list[int]) -> np.ndarray | None:
        """Choose the started seeds' first torques; returns every seed's Q-net inputs."""
        states = learner.state_inputs(obs) if learner is not None else None
        q = learner.q_grid(states) if learner is not None else None
        for i in started:
            u_q[i] = choose(i, q, 0.0)
        return states

    states = first_actions([i for i in range(seeds) if start(i, None)])
    mask = np.zeros((seeds, len(OBJECTIVES)), dtype=np.float32)
    rewards = np.zeros((seeds, len(OBJECTIVES)), dtype=np.float32)
    while any(r is not None for r in rollouts):
        terminal = np.zeros(seeds, dtype=bool)
        ended: dict[int, dict] = {}
        mask[:] = 0.0
        for i, rollout in enumerate(rollouts):
            if rollout is None:
                continue
            o, reward, terminated, truncated, info = rollout.env.step(u_q[i])
            rollout.add(o, reward, info)
            obs[i], rewards[i], terminal[i] = o, reward, terminated
            if rollout.spec.mode == "learn":
                mask[i] = learner.masks[rollout.spec.behaviour]
            if terminated or truncated:
                ended[i] = info
        next_states = learner.state_inputs(obs) if learner is not None else None
        q_next = learner.step(states, u_q, rewards, next_states, terminal, mask) if learner is not None else None
        states = next_states
        started = []
        for i, rollout in enumerate(rollouts):
            if rollout is None:
                continue
            if i in ended:
                if start(i, rollout.finish(bool(terminal[i]), ended[i])):
                    started.append(i)
            else:
                behaviour = rollout.spec.behaviour
                u_q[i] = choose(i, q_next, float(rewards[i, behaviour]) if behaviour is not None else 0.0)
        if started:
            states = first_actions(started)  # with the weights after this step's update


def run_episode(env: WorldEnv, learner: Learner | None, behaviour: int | None, mode: str, random: bool = False, record: bool = False) -> Episode:
    """One trial of one seed (see EpisodeSpec for the modes)."""
    done: list[Episode] = []

    def program():
        done.append((yield EpisodeSpec(behaviour, mode, random, record)))

    run_programs([env], learner, [program()])
    return done[0]


def make_learner(cfg: TrainConfig, env: WorldEnv, seeds: tuple[int, ...] | None = None) -> Learner:
    """The learner of `cfg` (its seed, or each of `seeds` side by side)."""
    offset, scale = input_scale(env.world, danger=cfg.env.danger_inputs)
    if cfg.env.field_inputs:
        offset, scale = np.append(offset, [0.0] * len(FIELD_BEARINGS)), np.append(scale, [math.pi] * len(FIELD_BEARINGS))
    return Learner(cfg.learner, cfg.env.qnet_torque_bound, offset, scale, len(OBJECTIVES), seeds or (cfg.seed,))


def evaluate_greedy(env: WorldEnv, learner: Learner, record: bool = False) -> list[Episode]:
    """Greedy rollouts of every behaviour, then of the potential field alone."""
    episodes = [run_episode(env, learner, b, "greedy", record=record) for b in range(len(OBJECTIVES))]
    episodes.append(run_episode(env, None, None, "controller", record=record))
    return episodes


# -- run folders ------------------------------------------------------------------------------


def default_run_dir(world: World, cfg: TrainConfig, root: Path = Path("runs")) -> Path:
    """runs/<world>-<recipe>-seed<S>, with -2, -3, ... appended if taken."""
    base = root / f"{world.name}-{cfg.recipe}{'' if cfg.learner.cross_criticism else '-nocc'}-seed{cfg.seed}"
    candidate, n = base, 1
    while candidate.exists():
        n += 1
        candidate = base.with_name(f"{base.name}-{n}")
    return candidate


def _save_checkpoint(run_dir: Path, trial: int, learner: Learner, index: int, trials: list[dict], evals: list[dict]) -> None:
    atomic_write_text(run_dir / "metrics.csv", csv_text(trials, TRIAL_FIELDS))
    atomic_write_text(run_dir / "evals.csv", csv_text(evals, EVAL_FIELDS))
    save_checkpoint(run_dir / "checkpoint.pt", trial, learner.state_dict(index), trials, evals)


class _StopAtTrialEnd:
    """Ctrl-C (SIGINT) or SIGTERM (what Slurm, Ray, systemd and `timeout` send) during training asks
    to stop at the end of the running trial.

    A KeyboardInterrupt raised where it falls could land inside pymunk's position or velocity
    callback, where cffi swallows it after the step is half done. So the signals only set a flag, and
    the loop stops at a trial boundary, where the state is whole and can be checkpointed.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.asked = False
        self._previous: dict = {}

    def __enter__(self):
        try:
            self._previous = {s: signal.signal(s, self._ask) for s in self.SIGNALS}
        except ValueError:  # not the main thread: no signal handling, the signals are the caller's
            self._previous = {}
        return self

    def _ask(self, signum, frame) -> None:
        self.asked = True

    def __exit__(self, *exc) -> None:
        for s, previous in self._previous.items():
            signal.signal(s, previous)


def load_learner(run_dir: Path) -> tuple[TrainConfig, WorldEnv, Learner]:
    """The config, environment and trained learner of a run folder (final model, else last checkpoint);
    RunFileError if a file is unusable."""
    run_dir = Path(run_dir)
    cfg = load_config(run_dir / "config.yaml")
    env = WorldEnv(load_world(run_dir / "world.yaml"), cfg.env)
    learner = make_learner(cfg, env)
    model, checkpoint = run_dir / "model.pt", run_dir / "checkpoint.pt"
    try:
        if model.exists():
            learner.net.load_parameters(load_model(model))
        elif checkpoint.exists():
            learner.load_state_dict(load_checkpoint(checkpoint)["learner"])
        else:
            raise TrainingRefused(f"{run_dir} holds no model.pt or checkpoint.pt: not a training run folder")
    except (RuntimeError, KeyError, TypeError, ValueError) as exc:  # tensors of other shapes than config.yaml's
        raise RunFileError(f"{model if model.exists() else checkpoint}: does not fit {run_dir / 'config.yaml'} ({exc})") from None
    return cfg, env, learner


# -- the loop ---------------------------------------------------------------------------------

ProgressFn = Callable[[int, int, Episode, float], None]
"""progress(trials finished, trials in all, the finished trial, trials per second)"""


def check_dynamics(world: World, cfg: TrainConfig) -> None:
    """Refuse to train if pymunk and the paper's model disagree on this world's robot and terrain."""
    from .crosscheck import format_table, validate_dynamics

    results = validate_dynamics(world, dt=cfg.env.dt, substeps=cfg.env.substeps, adaptive=cfg.env.adaptive_substeps)
    if not all(r.passed for r in results):
        raise TrainingRefused(
            "the dynamics cross-check failed, so training would not learn the paper's robot:\n" + format_table(results)
        )


@dataclass
class _SeedRun:
    """One seed's run folder and what it has written so far."""

    cfg: TrainConfig
    run_dir: Path
    world_path: Path | None
    resume: bool
    saved: TrainConfig | None = None
    trials: list[dict] = field(default_factory=list)
    evals: list[dict] = field(default_factory=list)
    start: int = 0
    interrupted: bool = False


def _open_run(world_path, cfg: TrainConfig | None, run_dir: Path, resume: bool) -> tuple[_SeedRun, World]:
    run_dir = Path(run_dir)
    if resume:
        if not (run_dir / "checkpoint.pt").exists():
            raise TrainingRefused(f"{run_dir} has no checkpoint.pt to resume from")
        saved = load_config(run_dir / "config.yaml")
        return _SeedRun(saved if cfg is None else cfg, run_dir, None, True, saved), load_world(run_dir / "world.yaml")
    if run_dir.exists() and any(p.name != LOCK_NAME for p in run_dir.iterdir()):
        raise TrainingRefused(f"{run_dir} already exists and is not empty; choose another --out, or --resume {run_dir}")
    return _SeedRun(cfg or TrainConfig(), run_dir, Path(world_path), False), load_world(world_path)


def _program(run: _SeedRun, learner: Learner, index: int, interrupt: _StopAtTrialEnd, stop_after: int | None, progress):
    """One seed's training as a sequence of episodes (see `run_programs`): the initial greedy
    evaluation of a new run, then trials in the paper's schedule, with greedy evaluations and
    checkpoints along the way."""
    cfg = run.cfg
    greedy = [EpisodeSpec(b, "greedy") for b in range(len(OBJECTIVES))]
    if not run.resume and cfg.eval_every:
        for spec in greedy:
            run.evals.append((yield spec).row(0, with_random=False))
    done_here = 0
    saved_at = time.monotonic()
    for trial in range(run.start, cfg.trials):
        stopping = stop_after is not None and done_here >= stop_after
        if interrupt.asked or stopping:  # Ctrl-C: keep every finished trial, then stop
            _save_checkpoint(run.run_dir, trial, learner, index, run.trials, run.evals)
            run.interrupted = not stopping
            return
        behaviour, random = schedule(trial)
        learner.set_schedule(trial, cfg.trials, index)
        episode = yield EpisodeSpec(behaviour, "learn", random)
        run.trials.append(episode.row(trial + 1))
        done_here += 1
        count = trial + 1
        if cfg.eval_every and (count % cfg.eval_every == 0 or count == cfg.trials):
            for spec in greedy:
                run.evals.append((yield spec).row(count, with_random=False))
        if count % cfg.checkpoint_every == 0 or count == cfg.trials or time.monotonic() - saved_at >= cfg.checkpoint_every_s:
            _save_checkpoint(run.run_dir, count, learner, index, run.trials, run.evals)
            saved_at = time.monotonic()
        if progress is not None:
            progress(episode)
    save_model(run.run_dir / "model.pt", learner.net.parameters(index))


def train_seeds(
    world_path: str | Path | None,
    cfgs: list[TrainConfig | None],
    run_dirs: list[str | Path],
    resume: bool = False,
    progress: ProgressFn | None = None,
    stop_after: int | None = None,
) -> list[Path]:
    """Train several seeds side by side in one process, each into its own run folder (as `train`
    would alone: the same files, the same figures). The configs may differ only in their seed.

    Ctrl-C stops every seed at the end of its running trial, checkpointed.
    """
    with contextlib.ExitStack() as claims:
        for run_dir in run_dirs:
            existed = Path(run_dir).exists()
            claims.enter_context(RunLock(run_dir))
            if not existed:  # a folder this call made: removed again if training never starts in it
                claims.callback(_remove_if_empty, Path(run_dir))
        return _train_claimed(world_path, cfgs, run_dirs, resume, progress, stop_after)


def _remove_if_empty(run_dir: Path) -> None:
    try:
        run_dir.rmdir()
    except OSError:
        pass


def _train_claimed(world_path, cfgs, run_dirs, resume, progress, stop_after) -> list[Path]:
    opened = [_open_run(world_path, cfg, run_dir, resume) for cfg, run_dir in zip(cfgs, run_dirs)]
    runs = [run for run, _ in opened]
    world = opened[0][1]
    first = runs[0].cfg
    for run, run_world in opened[1:]:
        if dataclasses.replace(run.cfg, seed=first.seed) != first or dataclasses.replace(run_world, source=world.source) != world:
            raise TrainingRefused(f"{run.run_dir}: seeds trained together must share the world and every setting but the seed")
    check_dynamics(world, first)
    torch.set_num_threads(1)
    envs = [WorldEnv(world, run.cfg.env) for run in runs]
    learner = make_learner(first, envs[0], tuple(run.cfg.seed for run in runs))
    for index, run in enumerate(runs):
        if run.resume:
            state = load_checkpoint(run.run_dir / "checkpoint.pt")
            try:
                learner.load_state_dict(state["learner"], index)
            except (RuntimeError, KeyError, TypeError, ValueError) as exc:
                raise RunFileError(f"{run.run_dir / 'checkpoint.pt'}: does not fit {run.run_dir / 'config.yaml'} ({exc})") from None
            run.start, run.trials, run.evals = state["trial"], state["trials"], state["evals"]
            if run.cfg.trials != run.saved.trials:
                atomic_write_text(run.run_dir / "config.yaml", config_to_yaml(run.cfg))
        else:
            run.run_dir.mkdir(parents=True, exist_ok=True)
            atomic_write_text(run.run_dir / "config.yaml", config_to_yaml(run.cfg))
            atomic_write_text(run.run_dir / "world.yaml", run.world_path.read_text(encoding="utf-8"))

    total = sum(run.cfg.trials - run.start for run in runs)
    began, finished = time.perf_counter(), 0

    def tick(episode: Episode) -> None:
        nonlocal finished
        finished += 1
        progress(finished, total, episode, finished / max(time.perf_counter() - began, 1e-9))

    with _StopAtTrialEnd() as interrupt:
        programs = [_program(run, learner, i, interrupt, stop_after, tick if progress else None) for i, run in enumerate(runs)]
        run_programs(envs, learner, programs)
    if any(run.interrupted for run in runs):
        raise KeyboardInterrupt
    return [run.run_dir for run in runs]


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
    return train_seeds(world_path, [cfg], [run_dir], resume, progress, stop_after)[0]
