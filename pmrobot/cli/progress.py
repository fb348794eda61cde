"""Progress bars on stderr: redrawn in place on a terminal, a line now and then otherwise."""

from __future__ import annotations

import sys


def print_bar(done: int, total: int, text: str, tty: bool) -> None:
    """One progress line on stderr: redrawn in place on a terminal, a new line otherwise."""
    filled = int(20 * done / total)
    line = f"[{'#' * filled}{'.' * (20 - filled)}] {text}"
    print(("\r" + line) if tty else line, end="" if tty and done < total else "\n", file=sys.stderr, flush=True)


def trial_progress(robots: int = 1):
    """A one-line progress bar on stderr (a line every 50 trials when stderr is not a terminal):
    trials done, the behaviour running (* a random-action trial), each behaviour's own return over
    its last 20 trials, trials per second (of all `robots` together) and time left."""
    from pmrobot.env.rewards import OBJECTIVES

    tty = sys.stderr.isatty()
    returns: dict[str, list[float]] = {}

    def show(count: int, total: int, episode, rate: float) -> None:
        history = returns.setdefault(episode.behaviour + (" random" if episode.random else ""), [])
        history.append(float(episode.returns[OBJECTIVES.index(episode.behaviour)]))
        del history[:-20]
        if not tty and count % 50 and count != total:
            return
        eta = (total - count) / rate if rate > 0 else 0.0
        running = " ".join(f"{name[0].upper()}{'*' if 'random' in name else ''} {sum(v) / len(v):+.0f}" for name, v in sorted(returns.items()))
        name = episode.behaviour + ("*" if episode.random else "")
        print_bar(count, total, f"{count}/{total} {name:<7} | return {running} | {rate:.0f}/s{f' on {robots} robots' if robots > 1 else ''}, {eta:.0f} s left", tty)

    return show


def frame_progress():
    tty = sys.stderr.isatty()

    def show(done: int, total: int) -> None:
        if tty or done == total:
            print_bar(done, total, f"frame {done}/{total}", tty)

    return show
