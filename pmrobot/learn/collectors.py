"""Robots side by side: worker processes that run a fitted learner's episodes between two refits.

Between refits the fitted learner's net does not change, and with `learner.trial_streams` a trial
depends only on that net and its index (its own random stream, a fresh physics space). So the
trials up to the next refit can run anywhere, in any order: each worker process has its own robot
in its own copy of the environment and a copy of the acting net, runs the episodes it is given and
sends back each one's record and the transitions it stored. Training pushes them into the one store
in trial order, so a run gives the same figures however many robots collect for it
(`pmrobot train --envs K`; tested).

Why whole episodes and not a batched choice every control step: a control step costs about 0.1 ms,
and a round trip between processes costs as much again (`pmrobot bench --learners` measures
both), so robots that wait for one process to choose for all of them every step cannot run faster
than one robot alone on a 2-core machine. Episodes cross the process boundary once each.
"""

from __future__ import annotations

import collections
import multiprocessing
import multiprocessing.connection
import traceback
from dataclasses import dataclass

import numpy as np

from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import TrainConfig
from pmrobot.learn.rollouts import Episode, EpisodeSpec, run_programs

MAX_ROBOTS = 64
"""the most robots (worker processes) one run may collect with"""

AHEAD = 2
"""jobs queued at each robot at a time (one running, one waiting: no robot idles for a round trip)"""


@dataclass(frozen=True)
class Job:
    """One episode for a robot: its spec, and for a learning trial its 0-based index (the worker sets
    the trial's exploration schedule and stream from it; None: an evaluation or a constant trial)."""

    spec: EpisodeSpec
    trial: int | None = None


def run_jobs(env: WorldEnv, learner, jobs: list[Job], trials: int) -> list[tuple[Episode, dict[str, np.ndarray]]]:
    """Each job's episode on `env` with `learner` (one seed), in order, and the transitions it stored
    (taken out of the learner's store, which is left empty)."""
    store, out = learner.stores[0], []
    for job in jobs:
        if job.trial is not None:
            learner.set_schedule(job.trial, trials)  # the worker's store is empty: no refit here, only the trial's schedule
        done: list[Episode] = []
        run_programs([env], learner, [_one(job.spec, done)])
        out.append((done[0], store.take()))
    return out


def _one(spec: EpisodeSpec, done: list):
    """An episode program of one episode, which it appends to `done`."""
    done.append((yield spec))


def _worker(connection, env: WorldEnv, cfg: TrainConfig, seed: int) -> None:
    """A robot's process: builds the learner's acting copy, then answers ("net", params) by loading
    them and ("jobs", jobs) with run_jobs' results, until None."""
    import signal

    import torch

    from pmrobot.learn.build import make_learner

    for signum in (signal.SIGINT, signal.SIGTERM):  # the training process decides when to stop, and ends its robots
        signal.signal(signum, signal.SIG_IGN)
    torch.set_num_threads(1)
    try:
        learner = make_learner(cfg, env, (seed,))
        connection.send(("ready", None))
        while (message := connection.recv()) is not None:
            kind, payload = message
            if kind == "net":
                learner.load_net(payload)
                connection.send(("ok", None))
            else:
                connection.send(("done", run_jobs(env, learner, payload, cfg.trials)))
    except (EOFError, KeyboardInterrupt):
        pass
    except Exception:  # the training process reports it and stops
        connection.send(("error", traceback.format_exc()))


class RobotsSideBySide:
    """`robots` worker processes, each with its own robot in a copy of `env`, collecting for one seed
    of a fitted learner with `learner.trial_streams` on. `load_net(params)` gives every robot the
    acting net; `run(jobs)` runs the jobs spread over the robots and returns their results in job
    order. A context manager: the processes end with it."""

    def __init__(self, env: WorldEnv, cfg: TrainConfig, seed: int, robots: int):
        context = multiprocessing.get_context("spawn")  # no fork of a process that holds torch's threads
        self.robots = robots
        self._connections, self._processes = [], []
        for _ in range(robots):
            mine, theirs = context.Pipe()
            process = context.Process(target=_worker, args=(theirs, env, cfg, seed), daemon=True, name="pmrobot-robot")
            process.start()
            theirs.close()
            self._connections.append(mine)
            self._processes.append(process)
        for connection in self._connections:
            self._receive(connection, "ready")

    def _receive(self, connection, expected: str):
        try:
            kind, payload = connection.recv()
        except EOFError:
            raise RuntimeError("a robot's worker process ended unexpectedly") from None
        if kind == "error":
            raise RuntimeError(f"a robot's worker process failed:\n{payload}")
        assert kind == expected, (kind, expected)
        return payload

    def load_net(self, params: dict) -> None:
        for connection in self._connections:
            connection.send(("net", params))
        for connection in self._connections:
            self._receive(connection, "ok")

    def run(self, jobs: list[Job]) -> list[tuple[Episode, dict[str, np.ndarray]]]:
        """The jobs' results in job order. Each robot has up to AHEAD jobs queued and gets the next
        as one comes back, so that robots with short episodes are not left waiting on one with long
        ones; which robot ran a job does not change its result."""
        pending = collections.deque(enumerate(jobs))
        queued: dict = {connection: collections.deque() for connection in self._connections}
        results: list = [None] * len(jobs)

        def give(connection) -> None:
            index, job = pending.popleft()
            connection.send(("jobs", [job]))
            queued[connection].append(index)

        for _ in range(AHEAD):
            for connection in self._connections:
                if pending:
                    give(connection)
        while any(queued.values()):
            for connection in multiprocessing.connection.wait([c for c, q in queued.items() if q]):
                results[queued[connection].popleft()] = self._receive(connection, "done")[0]
                if pending:
                    give(connection)
        return results

    def close(self) -> None:
        for connection in self._connections:
            try:
                connection.send(None)
            except (BrokenPipeError, OSError):
                pass
        for process in self._processes:
            process.join(timeout=5)
            if process.is_alive():
                process.terminate()
                process.join()
        for connection in self._connections:
            connection.close()
        self._connections, self._processes = [], []

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()
