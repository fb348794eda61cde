"""Training: the paper's trial schedule over the rollout engine, into run folders, with checkpoints,
resume and signals.

`train_seeds` (`train` for one seed) claims each run folder, cross-checks the dynamics, builds the
environments and the learner, then runs each seed's trials in the paper's schedule (Fig. 3:
energy, hasty, safe in turn; every other trial of each behaviour is a random-action trial) as an
episode program of `pmrobot.learn.rollouts`, with greedy evaluations for the learning curves and atomic
checkpoints (`pmrobot.learn.runfolder`) along the way. Ctrl-C and SIGTERM stop at the end of a trial.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import shutil
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from pmrobot.env.rewards import OBJECTIVES
from pmrobot.env.world_env import WorldEnv
from pmrobot.env.world_set_env import WorldSetEnv
from pmrobot.files.atomic import atomic_write_text
from pmrobot.learn.build import make_learner
from pmrobot.learn.config import TrainConfig, config_to_yaml, load_config
from pmrobot.learn.learner import GridActing
from pmrobot.learn.rollouts import METRIC_FIELDS, Episode, EpisodeSpec, Interrupted, run_programs
from pmrobot.learn.runfolder import (
    LOCK_NAME,
    PHYSICS_NAME,
    WORLDS_FOLDER,
    RunFileError,
    RunLock,
    TrainingRefused,
    csv_text,
    load_checkpoint,
    run_worlds,
    save_checkpoint,
    save_model,
    untaken,
)
from pmrobot.world.worldfile import World, load_world
from pmrobot.world.worldset import world_set_paths

TRIAL_FIELDS = ("trial", "behaviour", "random", "steps", *(f"return_{o}" for o in OBJECTIVES), *METRIC_FIELDS)
EVAL_FIELDS = ("trial", "behaviour", "steps", *(f"return_{o}" for o in OBJECTIVES), *METRIC_FIELDS)


TASK_STREAM = 7_001
"""the random stream of the tasks training draws: trial t of seed s runs the task of generator (s, TASK_STREAM, t),
whatever the learner draws, and a resumed run draws what an uninterrupted one would"""


WORLD_STREAM = 7_003
"""the random stream of the worlds training across a set draws: trial t of seed s runs world
generator (s, WORLD_STREAM, t).integers(number of worlds)"""

def training_world(worlds: int, seed: int, trial: int) -> int:
    """The place in the set of trial `trial`'s (0-based) world, for seed `seed` training across `worlds` worlds."""
    return int(np.random.default_rng([seed, WORLD_STREAM, trial]).integers(worlds))


def training_task(tasks, seed: int, trial: int) -> dict:
    """The reset options of trial `trial` (0-based) of seed `seed` on a world with tasks (`pmrobot.env.tasks.TaskSet`)."""
    return tasks.training_task(np.random.default_rng([seed, TASK_STREAM, trial])).options()


def own_task(world: World) -> dict:
    """The reset options of the world's own start and target."""
    return {"start": [*world.start_position, world.start_heading_deg], "target": list(world.target_position)}


def schedule(trial: int, random_trials: bool = True) -> tuple[int, bool]:
    """(behaviour index, random-action trial?) of a 0-based trial: E, H, S, E*, H*, S*, E, ...
    (`random_trials` false: E, H, S, E, H, S, ..., no random-action trial)"""
    return trial % len(OBJECTIVES), random_trials and (trial // len(OBJECTIVES)) % 2 == 1


# -- run folders ------------------------------------------------------------------------------


def constant_trials(cfg: TrainConfig, grid: np.ndarray) -> list[EpisodeSpec]:
    """`learner.constant_trials`: one learning episode per constant grid torque pair, on each
    behaviour's controller where they differ (`controller.behaviour_fields`), else on the one they share
    (each behaviour's too without cross-criticism, so that every component learns from them)."""
    shared = not cfg.env.controller.behaviour_fields and cfg.learner.cross_criticism
    return [EpisodeSpec(b, "learn", constant=(float(u[0]), float(u[1]))) for b in ((0,) if shared else range(len(OBJECTIVES))) for u in grid]


def default_run_dir(world: World, cfg: TrainConfig, root: Path = Path("runs"), worlds: int = 1) -> Path:
    """runs/<world>-<recipe>-seed<S> (across a set: runs/<first world>-and-<N-1>-more-...), with -2, -3, ... appended if taken."""
    name = world.name if worlds == 1 else f"{world.name}-and-{worlds - 1}-more"
    return untaken(root / f"{name}-{cfg.recipe}{'' if cfg.learner.cross_criticism else '-nocc'}-seed{cfg.seed}")


MIN_SLOW_TRIAL_S = 10.0
SLOW_TRIAL_S_PER_STEP = 0.01
"""a trial is reported as overlong past this much wall time per step of its time limit (10 x 1 ms; a
step takes about 0.15 ms), and never before 10 s"""


class _TrialWatch:
    """While training runs, a thread that says on stderr, once per trial, when a trial has run past
    its bound (max(10 s, SLOW_TRIAL_S_PER_STEP x the time limit's steps)): how long, and how to stop."""

    def __init__(self, runs: list, max_steps: float, poll_s: float = 1.0):
        self.poll_s = poll_s
        self.runs, self.bound = runs, max(MIN_SLOW_TRIAL_S, SLOW_TRIAL_S_PER_STEP * max_steps)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, name="pmrobot-trial-watch", daemon=True)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()

    def _watch(self) -> None:
        told: set = set()
        while not self._stop.wait(self.poll_s):
            for run in self.runs:
                began = run.trial_began
                if began is None or (run.run_dir, began) in told:
                    continue
                took = time.monotonic() - began
                if took > self.bound:
                    told.add((run.run_dir, began))
                    _say(
                        f"\n{run.run_dir}: trial {len(run.trials) + 1} has run {took:.0f} s, past its bound of {self.bound:.0f} s "
                        f"(its time limit is {self.bound / SLOW_TRIAL_S_PER_STEP:.0f} steps); still running. Ctrl-C stops at its end, "
                        "twice stops now\n"
                    )


def _save_checkpoint(run_dir: Path, trial: int, learner: GridActing, index: int, trials: list[dict], evals: list[dict]) -> None:
    atomic_write_text(run_dir / "metrics.csv", csv_text(trials, TRIAL_FIELDS))
    atomic_write_text(run_dir / "evals.csv", csv_text(evals, EVAL_FIELDS))
    save_checkpoint(run_dir / "checkpoint.pt", trial, learner.state_dict(index), trials, evals)


def _say(text: str) -> None:
    """Write to stderr from a signal handler: one system call, no buffered stream to re-enter."""
    try:
        os.write(2, text.encode())
    except OSError:
        pass


SECOND_SIGNAL_WINDOW_S = 5.0
"""a second Ctrl-C or SIGTERM within this many seconds of the first stops at once"""


class _StopAtTrialEnd:
    """Ctrl-C (SIGINT) or SIGTERM (what Slurm, Ray, systemd and `timeout` send) during training asks
    to stop at the end of the running trial, and says so on stderr at once; a second one within
    SECOND_SIGNAL_WINDOW_S stops now (`now` is set, and the rollout engine raises at its next step:
    the last checkpoint stands, nothing is half written).

    A KeyboardInterrupt raised where it falls could land inside pymunk's position or velocity
    callback, where cffi swallows it after the step is half done. So the signals only set flags, and
    the loop stops at a trial boundary (or, the second time, between two control steps).
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.asked = False
        self.signum = signal.SIGINT
        self.now = 0
        self._asked_at = -math.inf
        self._previous: dict = {}

    def __enter__(self):
        try:
            self._previous = {s: signal.signal(s, self._ask) for s in self.SIGNALS}
        except ValueError:  # not the main thread: no signal handling, the signals are the caller's
            self._previous = {}
        return self

    def _ask(self, signum, frame) -> None:
        name = signal.Signals(signum).name
        if self.asked and time.monotonic() - self._asked_at <= SECOND_SIGNAL_WINDOW_S:
            self.now = signum
            _say(f"\n{name} again: stopping now, between two control steps; the running trial is dropped\n")
            return
        self.asked, self.signum, self._asked_at = True, signum, time.monotonic()
        _say(f"\n{name}: stopping at the end of this trial, checkpointed; send it again within {SECOND_SIGNAL_WINDOW_S:g} s to stop now\n")

    def __exit__(self, *exc) -> None:
        for s, previous in self._previous.items():
            signal.signal(s, previous)




# -- the loop ---------------------------------------------------------------------------------

ProgressFn = Callable[[int, int, Episode, float], None]
"""progress(trials finished, trials in all, the finished trial, trials per second)"""


def check_dynamics(world: World | list[World], cfg: TrainConfig) -> dict:
    """Refuse to train if pymunk and the paper's model disagree on this world's robot and terrain
    (across a set: every scenario on each robot of the set, and every world's terrain); else the
    cross-check's certificate (`pmrobot.physics.crosscheck.certificate`)."""
    from pmrobot.physics.crosscheck import certificate, format_table, validate_dynamics

    worlds = world if isinstance(world, list) else [world]
    env, robots, results = cfg.env, set(), []
    for w in worlds:
        scenarios = validate_dynamics(w, dt=env.dt, substeps=env.substeps, adaptive=env.adaptive_substeps)
        results += scenarios if w.robot not in robots else scenarios[-1:]  # a robot's open-ground scenarios once
        robots.add(w.robot)
    if not all(r.passed for r in results):
        raise TrainingRefused(
            "the dynamics cross-check failed, so training would not learn the paper's robot:\n" + format_table(results)
        )
    return certificate(results, cfg.env.dt, cfg.env.substeps, cfg.env.adaptive_substeps)


@dataclass
class _SeedRun:
    """One seed's run folder and what it has written so far."""

    cfg: TrainConfig
    run_dir: Path
    world_paths: list[Path] | None
    resume: bool
    saved: TrainConfig | None = None
    trials: list[dict] = field(default_factory=list)
    evals: list[dict] = field(default_factory=list)
    start: int = 0
    interrupted: bool = False
    trial_began: float | None = None
    """when the running trial began (time.monotonic), for the watch on overlong trials"""
    log: object | None = None  # a livelog.TensorBoardLog, when asked for


def _open_run(world_path, cfg: TrainConfig | None, run_dir: Path, resume: bool) -> tuple[_SeedRun, list[World]]:
    """A seed's run and the worlds it trains on (`world_path`: one world, or a list of world
    arguments for `world_set_paths`)."""
    run_dir = Path(run_dir)
    if resume:
        if not (run_dir / "checkpoint.pt").exists():
            raise TrainingRefused(f"{run_dir} has no checkpoint.pt to resume from")
        saved = load_config(run_dir / "config.yaml")
        return _SeedRun(saved if cfg is None else cfg, run_dir, None, True, saved), run_worlds(run_dir)
    if run_dir.exists() and any(p.name != LOCK_NAME for p in run_dir.iterdir()):
        raise TrainingRefused(f"{run_dir} already exists and is not empty; choose another --out, or --resume {run_dir}")
    paths = world_set_paths(world_path if isinstance(world_path, (list, tuple)) else [world_path])  # paths, folders, sets or shipped names
    return _SeedRun(cfg or TrainConfig(), run_dir, paths, False), [load_world(p) for p in paths]


def _write_worlds(run: _SeedRun, worlds: list[World]) -> None:
    """The run folder's world.yaml (the set's first world: what evaluate drives by default) and, for a
    set, a copy of every world under worlds/."""
    texts = [p.read_text(encoding="utf-8") for p in run.world_paths]
    if len(texts) > 1:
        folder = run.run_dir / WORLDS_FOLDER
        folder.mkdir(exist_ok=True)
        width = max(4, len(str(len(texts) - 1)))
        for i, (world, text) in enumerate(zip(worlds, texts)):
            atomic_write_text(folder / f"{i:0{width}d}-{world.name}.yaml", text)
    atomic_write_text(run.run_dir / "world.yaml", texts[0])


def _greedy_specs(env: WorldEnv | WorldSetEnv) -> list[EpisodeSpec]:
    """The greedy evaluation of every behaviour (the learning curves), on the world's own task (across
    a set: the first world's)."""
    if isinstance(env, WorldSetEnv):
        first = env.world_env(0)
        own = {"world": 0, **(own_task(first.base_world) if first.task_set is not None else {})}
    else:
        own = own_task(env.base_world) if env.task_set is not None else None
    return [EpisodeSpec(b, "greedy", options=own) for b in range(len(OBJECTIVES))]


def _trial_spec(env: WorldEnv | WorldSetEnv, cfg: TrainConfig, trial: int) -> EpisodeSpec:
    """0-based trial `trial`'s episode in the paper's schedule, on its task where the world has tasks
    (across a set: on the world `training_world` draws, and its task)."""
    behaviour, random = schedule(trial, cfg.learner.random_trials)
    if isinstance(env, WorldSetEnv):
        index = training_world(len(env.worlds), cfg.seed, trial)
        tasks = env.world_env(index).task_set if cfg.env.tasks else None  # without tasks no world is built here (robots build their own)
        task = {"world": index, **(training_task(tasks, cfg.seed, trial) if tasks is not None else {})}
    else:
        task = training_task(env.task_set, cfg.seed, trial) if env.task_set is not None else None
    return EpisodeSpec(behaviour, "learn", random, options=task)


def _evaluated(run: _SeedRun, count: int, episode: Episode) -> None:
    run.evals.append(episode.row(count, with_random=False))
    if run.log is not None:
        run.log.evaluation(count, episode)


def _trial_done(run: _SeedRun, count: int, episode: Episode, learner: GridActing, index: int) -> None:
    run.trials.append(episode.row(count))
    if run.log is not None:
        run.log.trial(count, episode, learner.take_td_error(index))


def _evaluation_due(cfg: TrainConfig, count: int) -> bool:
    return bool(cfg.eval_every) and (count % cfg.eval_every == 0 or count == cfg.trials)


def _checkpoint_due(cfg: TrainConfig, count: int, saved_at: float) -> bool:
    return count % cfg.checkpoint_every == 0 or count == cfg.trials or time.monotonic() - saved_at >= cfg.checkpoint_every_s


def _program(run: _SeedRun, env: WorldEnv, learner: GridActing, index: int, interrupt: _StopAtTrialEnd, stop_after: int | None, progress):
    """One seed's training as a sequence of episodes (see `run_programs`): the initial greedy
    evaluation of a new run, then trials in the paper's schedule, with greedy evaluations and
    checkpoints along the way."""
    cfg = run.cfg
    greedy = _greedy_specs(env)
    if not run.resume and cfg.eval_every:
        for spec in greedy:
            _evaluated(run, 0, (yield spec))
    if not run.resume and cfg.learner.constant_trials:
        for spec in constant_trials(cfg, learner.grid):
            yield spec
    done_here = 0
    saved_at = time.monotonic()
    for trial in range(run.start, cfg.trials):
        stopping = stop_after is not None and done_here >= stop_after
        if interrupt.asked or stopping:  # Ctrl-C: keep every finished trial, then stop
            _save_checkpoint(run.run_dir, trial, learner, index, run.trials, run.evals)
            run.interrupted = not stopping
            return
        learner.set_schedule(trial, cfg.trials, index)
        run.trial_began = time.monotonic()
        episode = yield _trial_spec(env, cfg, trial)
        run.trial_began = None
        count = trial + 1
        _trial_done(run, count, episode, learner, index)
        done_here += 1
        if _evaluation_due(cfg, count):
            for spec in greedy:
                _evaluated(run, count, (yield spec))
        if _checkpoint_due(cfg, count, saved_at):
            _save_checkpoint(run.run_dir, count, learner, index, run.trials, run.evals)
            saved_at = time.monotonic()
        if progress is not None:
            progress(episode)
    save_model(run.run_dir / "model.pt", learner.net.parameters(index))


def _next_multiple(trial: int, every: int) -> int:
    return (trial // every + 1) * every


def _side_by_side(run: _SeedRun, env: WorldEnv, learner: GridActing, robots: int, interrupt: _StopAtTrialEnd, stop_after: int | None, progress) -> None:
    """`_program`'s run with `robots` robots collecting (`pmrobot.learn.collectors`; the fitted learner
    with learner.trial_streams): the trials up to the next refit, evaluation or checkpoint run side by
    side on the acting net, and their transitions enter the store in trial order, so the run writes
    what one robot's would. Ctrl-C stops at the end of the running block of trials."""
    from pmrobot.learn.collectors import Job, RobotsSideBySide

    cfg, store = run.cfg, learner.stores[0]
    greedy = [Job(spec) for spec in _greedy_specs(env)]

    with RobotsSideBySide(env, cfg, cfg.seed, robots) as crew:
        crew.load_net(learner.net.parameters(0))
        first = greedy if not run.resume and cfg.eval_every else []
        constants = [Job(spec) for spec in constant_trials(cfg, learner.grid)] if not run.resume and cfg.learner.constant_trials else []
        results = crew.run(first + constants)
        for episode, _ in results[: len(first)]:
            _evaluated(run, 0, episode)
        for _, transitions in results[len(first) :]:
            store.extend(transitions)
        trial, done_here, saved_at = run.start, 0, time.monotonic()
        while trial < cfg.trials:
            stopping = stop_after is not None and done_here >= stop_after
            if interrupt.asked or stopping:
                _save_checkpoint(run.run_dir, trial, learner, 0, run.trials, run.evals)
                run.interrupted = not stopping
                return
            learner.set_schedule(trial, cfg.trials)  # the refit that falls due here, as in one robot's run
            crew.load_net(learner.net.parameters(0))
            end = min(cfg.trials, _next_multiple(trial, cfg.learner.fit_every), _next_multiple(trial, cfg.checkpoint_every),
                      _next_multiple(trial, cfg.eval_every) if cfg.eval_every else cfg.trials)
            if stop_after is not None:
                end = min(end, trial + stop_after - done_here)
            jobs = [Job(_trial_spec(env, cfg, t), t) for t in range(trial, end)]
            results = crew.run(jobs + (greedy if _evaluation_due(cfg, end) else []))
            for t, (episode, transitions) in zip(range(trial, end), results):
                store.extend(transitions)
                _trial_done(run, t + 1, episode, learner, 0)
                if progress is not None:
                    progress(episode)
            for episode, _ in results[len(jobs) :]:
                _evaluated(run, end, episode)
            done_here += end - trial
            trial = end
            if _checkpoint_due(cfg, end, saved_at):
                _save_checkpoint(run.run_dir, end, learner, 0, run.trials, run.evals)
                saved_at = time.monotonic()
    save_model(run.run_dir / "model.pt", learner.net.parameters(0))


def train_seeds(
    world_path: str | Path | None,
    cfgs: list[TrainConfig | None],
    run_dirs: list[str | Path],
    resume: bool = False,
    progress: ProgressFn | None = None,
    stop_after: int | None = None,
    tensorboard: str | Path | None = None,
    robots: int = 1,
) -> list[Path]:
    """Train several seeds side by side in one process, each into its own run folder (as `train`
    would alone: the same files, the same figures). The configs may differ only in their seed.
    `robots` > 1: one seed's trials collected by that many robots in worker processes (`_side_by_side`).

    Ctrl-C stops every seed at the end of its running trial, checkpointed. `tensorboard`: also
    write live curves under that folder, one subfolder per run folder's name (`pmrobot.learn.livelog`).
    """
    if tensorboard is not None:
        from pmrobot.learn.livelog import require_tensorboard

        require_tensorboard()  # before any folder is claimed
    with contextlib.ExitStack() as claims:
        for run_dir in run_dirs:
            if not Path(run_dir).exists():  # a folder this call makes: removed again (after the lock) if nothing was written
                claims.callback(_remove_if_empty, Path(run_dir))
            claims.enter_context(RunLock(run_dir))
        return _train_claimed(world_path, cfgs, run_dirs, resume, progress, stop_after, tensorboard, claims, robots)


def _remove_if_empty(run_dir: Path) -> None:
    try:
        run_dir.rmdir()
    except OSError:
        pass


def check_robots(cfg: TrainConfig, robots: int, seeds: int = 1) -> None:
    """TrainingRefused unless `robots` robots can collect for this run (`_side_by_side`)."""
    if robots == 1:
        return
    from pmrobot.learn.collectors import MAX_ROBOTS

    if not 1 <= robots <= MAX_ROBOTS:
        raise TrainingRefused(f"--envs {robots}: robots side by side must number 1 to {MAX_ROBOTS}")
    if cfg.learner.kind != "fitted" or not cfg.learner.trial_streams:
        raise TrainingRefused(f"--envs {robots}: robots side by side need learner.kind fitted and learner.trial_streams: true (each trial "
                              "its own random stream, so that the trials between two refits can run anywhere); this config has "
                              f"learner.kind {cfg.learner.kind} and trial_streams {str(cfg.learner.trial_streams).lower()}")
    if seeds > 1:
        raise TrainingRefused(f"--envs {robots} trains one seed at a time; give one --seed, or train the seeds one after another")


def _train_claimed(world_path, cfgs, run_dirs, resume, progress, stop_after, tensorboard, claims, robots=1) -> list[Path]:
    opened = [_open_run(world_path, cfg, run_dir, resume) for cfg, run_dir in zip(cfgs, run_dirs)]
    runs = [run for run, _ in opened]
    check_robots(runs[0].cfg, robots, len(runs))
    worlds = opened[0][1]
    first = runs[0].cfg
    for run, run_worlds_ in opened[1:]:
        same = len(run_worlds_) == len(worlds) and all(dataclasses.replace(w, source=v.source) == v for w, v in zip(run_worlds_, worlds))
        if dataclasses.replace(run.cfg, seed=first.seed) != first or not same:
            raise TrainingRefused(f"{run.run_dir}: seeds trained together must share the world(s) and every setting but the seed")
    for world in worlds:
        if first.env.tasks and world.tasks is None:
            raise TrainingRefused(f"env.tasks is on, but the world '{world.name}' ({world.source}) has no tasks section: add one "
                                  "(docs/tasks.md), or set env.tasks: false")
    if len(worlds) > 1:  # before any field is solved or the cross-check runs
        WorldSetEnv.check(first.env, worlds)
    world = worlds[0]
    physics = json.dumps(check_dynamics(worlds if len(worlds) > 1 else world, first), indent=2) + "\n"
    torch.set_num_threads(1)
    envs = [WorldSetEnv(worlds, run.cfg.env) if len(worlds) > 1 else WorldEnv(world, run.cfg.env) for run in runs]
    for env in envs:
        env.fresh_physics = first.learner.trial_streams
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
            _write_worlds(run, worlds)
        if not run.resume or not (run.run_dir / PHYSICS_NAME).exists():
            atomic_write_text(run.run_dir / PHYSICS_NAME, physics)

    if tensorboard is not None:
        from pmrobot.learn.livelog import TensorBoardLog

        for run in runs:
            run.log = TensorBoardLog(Path(tensorboard) / run.run_dir.resolve().name)
            claims.callback(run.log.close)
        learner.track_td = True
    total = sum(run.cfg.trials - run.start for run in runs)
    began, finished = time.perf_counter(), 0

    def tick(episode: Episode) -> None:
        nonlocal finished
        finished += 1
        progress(finished, total, episode, finished / max(time.perf_counter() - began, 1e-9))

    if robots > 1:
        with _StopAtTrialEnd() as interrupt:
            _side_by_side(runs[0], envs[0], learner, robots, interrupt, stop_after, tick if progress else None)
        if runs[0].interrupted or interrupt.asked:
            raise Interrupted(interrupt.signum)
        return [runs[0].run_dir]
    with _StopAtTrialEnd() as interrupt:
        programs = [_program(run, envs[i], learner, i, interrupt, stop_after, tick if progress else None) for i, run in enumerate(runs)]
        with _TrialWatch(runs, envs[0].time_limit_s / first.env.dt):
            try:
                run_programs(envs, learner, programs, interrupt)
            except Interrupted:
                for run in runs:  # a new folder stopped before its first checkpoint holds nothing to resume: gone again
                    if not run.resume and not (run.run_dir / "checkpoint.pt").exists():
                        for name in ("config.yaml", "world.yaml", "metrics.csv", "evals.csv", PHYSICS_NAME):
                            (run.run_dir / name).unlink(missing_ok=True)
                        shutil.rmtree(run.run_dir / WORLDS_FOLDER, ignore_errors=True)
                raise
    if any(run.interrupted for run in runs) or interrupt.asked:  # asked as the last trial ended: the models are saved, but stop
        raise Interrupted(interrupt.signum)
    return [run.run_dir for run in runs]


def train(
    world_path: str | Path | None,
    cfg: TrainConfig | None,
    run_dir: str | Path,
    resume: bool = False,
    progress: ProgressFn | None = None,
    stop_after: int | None = None,
    tensorboard: str | Path | None = None,
    robots: int = 1,
) -> Path:
    """Train into `run_dir` (new; `cfg` None: the defaults) or continue the run there (`resume`;
    `cfg` None: the run's own config). Returns the run folder.

    `stop_after` ends the session after that many trials, as Ctrl-C would (for tests).
    """
    return train_seeds(world_path, [cfg], [run_dir], resume, progress, stop_after, tensorboard, robots)[0]
