"""Live training curves in TensorBoard (`pmrobot train --tensorboard DIR`; the `tensorboard` extra).

Per trial (step = the trial's number): the running behaviour's return on every objective
(`trial/<behaviour>/return_<objective>`), its time, energy and danger time, and the learner's mean
|TD error| per component over the trial's updates (`td_error/<objective>`). Per greedy evaluation:
each behaviour's return on its own objective, time, energy, danger time and whether it arrived
(`greedy/<behaviour>/...`). The CSVs of the run folder stay the record; these are a view of them.
"""

from __future__ import annotations

import math
from pathlib import Path

from pmrobot.env.rewards import OBJECTIVES

EXTRA = "pip install -e '.[tensorboard]'"


class LiveLogError(Exception):
    """TensorBoard logging was asked for and cannot be done."""


def require_tensorboard() -> None:
    """LiveLogError unless torch's TensorBoard writer can be imported."""
    try:
        from torch.utils.tensorboard import SummaryWriter  # noqa: F401
    except ImportError as exc:
        raise LiveLogError(f"--tensorboard needs the tensorboard package ({exc}); install it with {EXTRA}") from None


class TensorBoardLog:
    """One run's event file under `log_dir`."""

    def __init__(self, log_dir: str | Path):
        require_tensorboard()
        from torch.utils.tensorboard import SummaryWriter

        self.writer = SummaryWriter(log_dir=str(log_dir))

    def trial(self, number: int, episode, td_error) -> None:
        w, name = self.writer, episode.behaviour + ("_random" if episode.random else "")
        for objective, value in zip(OBJECTIVES, episode.returns):
            w.add_scalar(f"trial/{name}/return_{objective}", float(value), number)
        w.add_scalar(f"trial/{name}/time_s", episode.time_s, number)
        w.add_scalar(f"trial/{name}/energy", episode.energy, number)
        w.add_scalar(f"trial/{name}/danger_time_s", episode.danger_time_s, number)
        for objective, value in zip(OBJECTIVES, td_error):
            if not math.isnan(value):
                w.add_scalar(f"td_error/{objective}", float(value), number)

    def evaluation(self, number: int, episode) -> None:
        w, b = self.writer, episode.behaviour
        w.add_scalar(f"greedy/{b}/return_{b}", float(episode.returns[OBJECTIVES.index(b)]), number)
        w.add_scalar(f"greedy/{b}/time_s", episode.time_s, number)
        w.add_scalar(f"greedy/{b}/energy", episode.energy, number)
        w.add_scalar(f"greedy/{b}/danger_time_s", episode.danger_time_s, number)
        w.add_scalar(f"greedy/{b}/reached", float(episode.reached), number)

    def close(self) -> None:
        self.writer.flush()
        self.writer.close()
