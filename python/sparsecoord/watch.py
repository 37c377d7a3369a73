"""A run's episode counter, watched from another thread: the progress lines of ``run`` and
``bench`` for slow learners.

The core's loops record the episodes they finish (sampling, learning, evaluation), and the
agents whose coordinated states identification has computed, in a slot of the thread that
runs them, while the GIL is released; a Python learner records its own
with ``report``. ``watching`` reads the slot every few seconds on a daemon thread and hands
a ``Snapshot`` to a callback, so a line appears even while the core holds the thread.
"""

from __future__ import annotations

import math
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Callable, Iterator, Literal, Optional, TextIO

from sparsecoord import _core
from sparsecoord.limits import MAX_COUNT

#: What a run may be doing; ``idle`` until it reports anything.
Phase = Literal["idle", "sampling", "identification", "learning", "evaluation"]

#: Seconds between progress lines of ``run`` and ``bench`` (``--progress``).
DEFAULT_INTERVAL = 5.0


def report(phase: Phase, done: int, total: int) -> None:
    """Records that ``done`` of ``total`` episodes of ``phase`` are finished. For learners
    written in Python: call it as episodes end, and ``run`` and ``bench`` show it. Cheap, and
    a no-op unless someone watches this thread."""
    _core.report_progress(phase, done, total)


@dataclass(frozen=True)
class Snapshot:
    """Where a run stood when the watcher looked."""

    phase: str
    done: int
    total: int
    seconds: float  # since the watch began

    def describe(self) -> str:
        """``learning, episode 4,201 of 10,000 (12 s)``, ``identification, agent 4 of 8 (40 s)``:
        the episode or agent under way, counted from 1 as everywhere in the command line's text
        (``done`` of them are finished; the last one once all are), or ``running (12 s)``
        before the run has reported anything."""
        elapsed = f"({self.seconds:.0f} s)"
        if self.phase == "idle":
            return f"running {elapsed}"
        if self.total <= 0:
            return f"{self.phase} {elapsed}"
        unit = "agent" if self.phase == "identification" else "episode"
        current = min(max(self.done, 0) + 1, self.total)
        return f"{self.phase}, {unit} {current:,} of {self.total:,} {elapsed}"


def check_interval(value: Any, name: str = "--progress") -> float:
    """Seconds between progress lines: a number in [0, MAX_COUNT]; 0 turns them off."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"{name} must be a number of seconds, got {type(value).__name__}")
    if not (math.isfinite(value) and 0 <= value <= MAX_COUNT):
        raise ValueError(f"{name} must be a number of seconds in [0, {MAX_COUNT}] (0: no progress lines), "
                         f"got {value!r}")
    return float(value)


@contextmanager
def watching(callback: Callable[[Snapshot], None], interval: float = DEFAULT_INTERVAL) -> Iterator[None]:
    """Calls ``callback(snapshot)`` every ``interval`` seconds, from a daemon thread, while the
    block runs in this thread (the first call after one interval: quick runs see none). An
    interval of 0 watches nothing."""
    interval = check_interval(interval, "interval")
    if interval == 0:
        yield
        return
    slot = _core.thread_progress()
    slot.reset()
    start = time.monotonic()
    stop = threading.Event()

    def look() -> None:
        while not stop.wait(interval):
            callback(Snapshot(slot.phase, slot.done, slot.total, time.monotonic() - start))

    watcher = threading.Thread(target=look, name="sparsecoord-progress", daemon=True)
    watcher.start()
    try:
        yield
    finally:
        stop.set()
        watcher.join()
        slot.reset()


def line_writer(label: str, stream: Optional[TextIO] = None) -> Callable[[Snapshot], None]:
    """A callback that writes ``label: <snapshot>`` as one line to ``stream`` (stderr), in one
    write, so lines of concurrent workers do not interleave; on a terminal it first clears
    the line, which a progress bar may occupy."""

    def write(snapshot: Snapshot) -> None:
        out = stream or sys.stderr
        clear = "\r\x1b[2K" if is_terminal(out) else ""
        try:
            out.write(f"{clear}{label}: {snapshot.describe()}\n")
            out.flush()
        except (OSError, ValueError):  # a closed stream: progress is not worth failing a run
            pass

    return write


def is_terminal(stream: Any) -> bool:
    """Whether ``stream`` is a terminal (False for files, pipes and closed streams)."""
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
