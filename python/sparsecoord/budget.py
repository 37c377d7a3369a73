"""Budgets of a run, in time and in memory.

Time: a run that takes longer than its ``time_limit`` is stopped with ``TimeLimitExceeded``,
whether it is in Python or in the C++ core (whose loops notice pending signals; see
``interrupt.hpp``). A learner whose greedy policy livelocks then costs its budget, not 1,000
evaluation episodes at the 50,000-step cap. The budget is a real-time timer (``SIGALRM``), so
it works in the main thread of a POSIX process: ``train`` in a script, ``sparsecoord run``, and
``bench``'s local workers. The error says the phase the run was in (``learning``,
``evaluation``, ...) and its episode, from the thread's progress slot (``sparsecoord.watch``):
the core's loops record theirs, a Python learner its own with ``watch.report``.

Memory: a core learner that would create more augmented entries than its ``max_entries``
parameter allows is stopped by the core with ``EntryLimitExceeded`` (docs/limits.md).
"""

from __future__ import annotations

import math
import signal
import threading
from contextlib import contextmanager
from typing import Any, Iterator, Optional

from sparsecoord import _core
from sparsecoord._core import EntryLimitExceeded
from sparsecoord.limits import MAX_COUNT

__all__ = ["EntryLimitExceeded", "TimeLimitExceeded", "budgets_available", "check_time_limit", "time_limit"]


class TimeLimitExceeded(RuntimeError):
    """A run went past its time limit (the work done so far is discarded). ``phase``: what it
    was doing (``sampling``, ``identification``, ``learning``, ``evaluation``; ``idle`` if it
    reported nothing), ``done`` and ``total``: the episodes (agents, in identification) of that
    phase finished and due."""

    phase: str = "idle"
    done: int = 0
    total: int = 0


def stopped_in(phase: str, done: int, total: int) -> str:
    """``in learning, episode 4,201 of 10,000``: where a run stood (counted from 1, as the
    progress lines count), or that it reported nothing."""
    if phase == "idle":
        return "before it reported a phase (a Python learner reports its own: sparsecoord.watch.report)"
    if total <= 0:
        return f"in {phase}"
    unit = "agent" if phase == "identification" else "episode"
    return f"in {phase}, {unit} {min(max(done, 0) + 1, total):,} of {total:,}"


def check_time_limit(value: Any, name: str = "time_limit") -> Optional[float]:
    """``None`` (no limit) or a number of seconds in (0, MAX_COUNT]."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"{name} must be a number of seconds or None, got {type(value).__name__}")
    if not (math.isfinite(value) and 0 < value <= MAX_COUNT):
        raise ValueError(f"{name} must be a number of seconds in (0, {MAX_COUNT}], got {value!r}")
    if not budgets_available():
        raise ValueError(f"{name} needs the main thread of a POSIX process (a SIGALRM timer); "
                         "run without it here (e.g. in Dask worker threads)")
    return float(value)


def budgets_available() -> bool:
    return hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()


@contextmanager
def time_limit(seconds: Optional[float], what: str) -> Iterator[None]:
    """Raises TimeLimitExceeded inside the block once ``seconds`` have passed (no limit: None),
    naming the phase the block was in."""
    if seconds is None:
        yield
        return
    slot = _core.thread_progress()  # from now on the core's loops in this thread record their phase
    slot.reset()

    def expire(signum: int, frame: Any) -> None:
        phase, done, total = slot.phase, slot.done, slot.total
        error = TimeLimitExceeded(f"{what} stopped at its time limit of {seconds:g} s {stopped_in(phase, done, total)}")
        error.phase, error.done, error.total = phase, done, total
        raise error

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
