"""Budgets of a run, in time and in memory.

Time: a run that takes longer than its ``time_limit`` is stopped with ``TimeLimitExceeded``,
whether it is in Python or in the C++ core (whose loops notice pending signals; see
``interrupt.hpp``). A learner whose greedy policy livelocks then costs its budget, not 1,000
evaluation episodes at the 50,000-step cap. The budget is a real-time timer (``SIGALRM``), so
it works in the main thread of a POSIX process: ``train`` in a script, ``sparsecoord run``, and
``bench``'s local workers.

Memory: a core learner that would create more augmented entries than its ``max_entries``
parameter allows is stopped by the core with ``EntryLimitExceeded`` (docs/limits.md).
"""

from __future__ import annotations

import math
import signal
import threading
from contextlib import contextmanager
from typing import Any, Iterator, Optional

from sparsecoord._core import EntryLimitExceeded
from sparsecoord.limits import MAX_COUNT

__all__ = ["EntryLimitExceeded", "TimeLimitExceeded", "budgets_available", "check_time_limit", "time_limit"]


class TimeLimitExceeded(RuntimeError):
    """A run went past its time limit (the work done so far is discarded)."""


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
    """Raises TimeLimitExceeded inside the block once ``seconds`` have passed (no limit: None)."""
    if seconds is None:
        yield
        return

    def expire(signum: int, frame: Any) -> None:
        raise TimeLimitExceeded(f"{what} stopped at its time limit of {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
