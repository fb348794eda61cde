"""`pmrobot sweep`: many training runs (worlds x configs x overrides x seeds), each a cell with its own
run folder, on a local process pool or on Ray.

The sweep file (`pmrobot.experiments.campaigns.sweepfile`) names the worlds, configs, seeds and a grid of overrides.
Every combination is an arm; every arm runs every seed; a cell
is one arm and one seed, trained as `pmrobot train` would and then evaluated (evaluation.json).
A cell whose run folder holds model.pt and evaluation.json is complete and skipped; one with a
checkpoint resumes from it; so a stopped sweep, started again, finishes only what is missing. A
failed cell is reported with its error and does not stop the others.
"""

from __future__ import annotations

import contextlib
import json
import multiprocessing
import os
import shutil
import signal
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from pmrobot.experiments.campaigns.sweepfile import Cell, Sweep, SweepError
from pmrobot.files.atomic import atomic_write_text
from pmrobot.files.yamlread import FileProblems, Problem
from pmrobot.learn.config import ConfigError, TrainConfig, load_config
from pmrobot.learn.runfolder import LOCK_NAME, PHYSICS_NAME, WORLDS_FOLDER, RunFolderBusy, RunLock, trials_done

RUN_FILES = {"config.yaml", "world.yaml", "metrics.csv", "evals.csv", PHYSICS_NAME}
"""what a cell that never reached its first checkpoint may hold: removed when it starts again"""


# -- running cells ------------------------------------------------------------------------------


def cell_complete(run_dir: Path, evaluate_worlds: tuple[str, ...] = ()) -> bool:
    done = (run_dir / "model.pt").exists() and (run_dir / "evaluation.json").exists()
    return done and (not evaluate_worlds or (run_dir / f"evaluation-worlds-{WORLDS_LABEL}.json").exists())


WORLDS_LABEL = "unseen"
"""a sweep cell's read-out on the sweep's evaluate_worlds: evaluation-worlds-unseen.json"""


def _saved_config(run_dir: Path) -> TrainConfig | None:
    try:
        return load_config(run_dir / "config.yaml")
    except ConfigError:
        return None


ANOTHER_CONFIGURATION = "another configuration (will fail)"


def cell_state(cell: Cell, out: Path) -> str:
    """'complete', 'stopped at trial N of M', 'not started', or ANOTHER_CONFIGURATION."""
    run_dir = out / "cells" / cell.name
    if (run_dir / "config.yaml").exists() and _saved_config(run_dir) != cell.config:
        return ANOTHER_CONFIGURATION
    if cell_complete(run_dir, cell.evaluate_worlds):
        return "complete"
    if (run_dir / "checkpoint.pt").exists():
        return f"stopped at trial {trials_done(run_dir)} of {cell.config.trials}"
    return "not started"


def run_cell(world: str, cfg: TrainConfig, run_dir: str, evaluate_worlds: tuple[str, ...] = ()) -> dict:
    """Train (or resume) and evaluate one cell (on `evaluate_worlds` too, if any); never raises:
    {'status': 'done'|'failed', 'error', 'seconds'}."""
    from pmrobot.experiments.evaluation.run import evaluate_run
    from pmrobot.learn.training import train

    began = time.perf_counter()
    run_dir = Path(run_dir)
    if _stop_requested:  # a cell queued to this worker before the Ctrl-C: not started
        return {"status": "interrupted", "error": "interrupted", "seconds": 0.0}
    try:
        lock = RunLock(run_dir).acquire()  # two sweeps on one folder split the cells between them
    except RunFolderBusy as exc:
        return {"status": "elsewhere", "error": str(exc), "seconds": 0.0}
    try:
        if cell_complete(run_dir, evaluate_worlds):  # finished by another sweep process meanwhile
            return {"status": "skipped", "error": None, "seconds": 0.0}
        if not (run_dir / "model.pt").exists():
            if (run_dir / "checkpoint.pt").exists():
                train(None, cfg, run_dir, resume=True)
            else:
                stray = {p.name for p in run_dir.iterdir()} - RUN_FILES - {LOCK_NAME, WORLDS_FOLDER}
                if stray:
                    raise RuntimeError(f"{run_dir} holds files a run does not write ({', '.join(sorted(stray))}); move them away")
                for name in RUN_FILES:
                    (run_dir / name).unlink(missing_ok=True)
                shutil.rmtree(run_dir / WORLDS_FOLDER, ignore_errors=True)
                if cfg.peer.algo != "none":  # a stock learner's cell: trained whole (a stopped one starts again)
                    from pmrobot.learn.peer import train_peer

                    train_peer(world, cfg, run_dir)
                else:
                    train(world, cfg, run_dir)
        with _interruptible():
            evaluate_run(run_dir, figures=False)
            if evaluate_worlds:
                from pmrobot.experiments.evaluation.worlds import evaluate_worlds as on_worlds

                on_worlds(run_dir, list(evaluate_worlds), figures=False, label=WORLDS_LABEL)
        return {"status": "done", "error": None, "seconds": time.perf_counter() - began}
    except KeyboardInterrupt:
        _request_stop()
        return {"status": "interrupted", "error": "interrupted", "seconds": time.perf_counter() - began}
    except Exception as exc:  # a failed cell is reported, not fatal
        message = "; ".join(map(str, exc.problems)) if isinstance(exc, FileProblems) else f"{type(exc).__name__}: {exc}"
        return {"status": "failed", "error": message, "seconds": time.perf_counter() - began}
    finally:
        lock.release()


def _manifest(sweep: Sweep, out: Path) -> dict:
    return {
        "name": sweep.name,
        "sweep_file": str(sweep.source),
        "cells": [
            {"name": c.name, "arm": c.arm, "family": c.family, "seed": c.config.seed, "world": c.world, "overrides": {k: v for k, v in c.overrides}}
            for c in sweep.cells
        ],
    }


def prepare(sweep: Sweep, out: Path) -> None:
    """Create the sweep folder and write the sweep file's copy and the manifest (a sweep file may
    grow — more seeds, more values — and run again into the same folder)."""
    (out / "cells").mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "sweep.yaml", sweep.source.read_text(encoding="utf-8"))
    atomic_write_text(out / "sweep.json", json.dumps(_manifest(sweep, out), indent=2) + "\n")


def _ray_tasks(address: str | None):
    try:
        import ray
    except ImportError:
        raise SweepError([Problem("--backend", 1, 1, "", "ray is not installed: pip install 'pmrobot[ray]'")]) from None
    if not ray.is_initialized():
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            # Ray starts its workers at nice 15; a local pool's run at the user's own priority. Beside any
            # other work (a test suite's other processes, say) nice-15 cells starved: a 4-trial cell took
            # 30-50 s against 5 s in the pool. A value the user set is kept.
            os.environ.setdefault("RAY_worker_niceness", "0")
            ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False)
    remote = ray.remote(num_cpus=1)(run_cell)

    def submit(cells_and_dirs):
        futures = {remote.remote(c.world, c.config, str(d), c.evaluate_worlds): c for c, d in cells_and_dirs}
        pending = list(futures)
        try:
            while pending:
                ready, pending = ray.wait(pending, num_returns=1)
                yield futures[ready[0]], ray.get(ready[0])
        except KeyboardInterrupt:
            for future in pending:  # running cells keep their last checkpoint
                ray.cancel(future)
            raise

    return submit


@contextlib.contextmanager
def _interruptible():
    """While a cell evaluates, Ctrl-C stops it at once: evaluation has no trial to end at, and it
    writes evaluation.json only when done, so a stopped cell is evaluated again next time. (Pool
    workers ignore Ctrl-C outside training; without this a stop waited for every evaluation.)"""
    try:
        previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    except ValueError:  # not the main thread: the signals are the caller's
        yield
        return
    try:
        if _stop_requested:  # the Ctrl-C came between training and evaluation
            raise KeyboardInterrupt
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


_stop_requested = False
"""set in a pool worker by a Ctrl-C: the cells already queued to it then return at once"""


def _request_stop(*_) -> None:
    global _stop_requested
    _stop_requested = True


def _ignore_interrupts() -> None:
    """Pool workers only note a Ctrl-C while idle (the pool has queued them their next cell already,
    which then does not start); a training cell installs its own handler (it stops at the end of its
    trial and checkpoints), an evaluating one stops at once."""
    signal.signal(signal.SIGINT, _request_stop)


def _to_workers(signum: int) -> None:
    """Send `signum` to this process's worker processes (the pool's)."""
    for child in multiprocessing.active_children():
        with contextlib.suppress(ProcessLookupError):
            os.kill(child.pid, signum)


def _stop_on_sigterm(signum, frame) -> None:
    """SIGTERM to the sweep process alone (`kill`, a scheduler) stops the sweep as Ctrl-C to the whole
    group does: the workers are told as a terminal would tell them, and the sweep waits for them.
    Without it the sweep died at once and its workers trained on, orphaned."""
    _to_workers(signal.SIGINT)
    raise KeyboardInterrupt


@contextlib.contextmanager
def _sigterm_stops():
    try:
        previous = signal.signal(signal.SIGTERM, _stop_on_sigterm)
    except ValueError:  # not the main thread: the signals are the caller's
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _local_tasks(workers: int):
    def submit(cells_and_dirs):
        pool = ProcessPoolExecutor(max_workers=workers, initializer=_ignore_interrupts)
        with _sigterm_stops():
            try:
                futures = {pool.submit(run_cell, c.world, c.config, str(d), c.evaluate_worlds): c for c, d in cells_and_dirs}
                for future in as_completed(futures):
                    yield futures[future], future.result()
            except KeyboardInterrupt:
                # The workers got the Ctrl-C too: each running cell ends its trial and checkpoints. A
                # second SIGTERM while they do goes on to them (a training stops at once on a second signal).
                with contextlib.suppress(ValueError):
                    signal.signal(signal.SIGTERM, lambda signum, frame: _to_workers(signal.SIGTERM))
                pool.shutdown(wait=True, cancel_futures=True)
                raise
        pool.shutdown(wait=True)

    return submit


def run_sweep(sweep: Sweep, out: Path, backend: str = "local", address: str | None = None, workers: int | None = None, log=print) -> dict:
    """Run every incomplete cell; returns {cell name: result}. Complete cells are 'skipped'."""
    prepare(sweep, out)
    results: dict[str, dict] = {}
    todo = []
    for cell in sweep.cells:
        run_dir = out / "cells" / cell.name
        state = cell_state(cell, out)
        if state == ANOTHER_CONFIGURATION:
            error = f"{run_dir} holds a run of another configuration (the sweep file changed?); remove it or choose another --out"
            results[cell.name] = {"status": "failed", "error": error, "seconds": 0.0}
        elif state == "complete":
            results[cell.name] = {"status": "skipped", "error": None, "seconds": 0.0}
        else:
            todo.append((cell, run_dir))
    log(f"sweep {sweep.name}: {len(sweep.cells)} cells, {len(results)} complete, {len(todo)} to run ({backend}) -> {out}")
    submit = _ray_tasks(address) if backend == "ray" else _local_tasks(workers or os.cpu_count() or 1)
    for done, (cell, result) in enumerate(submit(todo), 1):
        results[cell.name] = result
        if result["status"] == "done":
            what = f"done in {result['seconds']:.0f} s"
        elif result["status"] in ("skipped", "elsewhere"):
            what = "complete (another sweep process ran it)" if result["status"] == "skipped" else "running in another process"
        else:
            what = f"{result['status'].upper()}: {result['error']}"
        log(f"[{done}/{len(todo)}] {cell.name}: {what}")
    status = {name: results[name] for name in (c.name for c in sweep.cells)}
    atomic_write_text(out / "status.json", json.dumps(status, indent=2) + "\n")
    return status
