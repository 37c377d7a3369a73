"""Progress of a sweep: a redrawn bar on a terminal, plain lines otherwise (logs, pipes).

The bar shows runs done out of the total, failures, elapsed time, an ETA from the mean time
per finished run, and the runs in flight. Without a terminal each finished run is one line,
and a heartbeat line is printed every minute while runs are in flight.
"""

from __future__ import annotations

import shutil
import sys
import time
from typing import Callable, List, Optional, TextIO

from sparsecoord.watch import is_terminal


def format_duration(seconds: float) -> str:
    """``42s``, ``3m05s``, ``2h07m``."""
    seconds = max(0, int(round(seconds)))
    if seconds < 60:
        return f"{seconds}s"
    minutes, seconds = divmod(seconds, 60)
    if minutes < 60:
        return f"{minutes}m{seconds:02d}s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours}h{minutes:02d}m"


class Progress:
    """Reports ``total`` runs as they start and finish."""

    HEARTBEAT = 60.0  # seconds between plain status lines while nothing finishes

    def __init__(self, total: int, stream: Optional[TextIO] = None, interactive: Optional[bool] = None,
                 clock: Callable[[], float] = time.monotonic):
        self.total = total
        self.stream = stream or sys.stdout
        self.interactive = is_terminal(self.stream) if interactive is None else interactive
        self.clock = clock
        self.start = clock()
        self.done = 0
        self.failed = 0
        self.running: List[str] = []
        self._last_line = self.start
        #: how long the driver may wait before calling ``tick`` (the bar's clock redraws)
        self.interval = 0.5 if self.interactive else 5.0

    # -- events -------------------------------------------------------------------------------
    def started(self, label: str) -> None:
        self.running.append(label)
        self._draw()

    def finished(self, label: str, ok: bool, seconds: float, error: Optional[str] = None) -> None:
        if label in self.running:
            self.running.remove(label)
        self.done += 1
        self.failed += 0 if ok else 1
        status = "ok" if ok else "FAILED"
        line = f"[{self.done:>{len(str(self.total))}}/{self.total}] {status:<6} {label}  {seconds:.1f} s"
        if error:
            line += f"  {error}"
        if self.interactive:
            if not ok:
                self._print_above(line)
            self._draw()
        else:
            self._write(f"{line}  (elapsed {format_duration(self.elapsed())}, ETA {self.eta()})\n")

    def tick(self) -> None:
        """Time passed: redraw the bar, or print a heartbeat line now and then."""
        if self.interactive:
            self._draw()
        elif self.running and self.clock() - self._last_line >= self.HEARTBEAT:
            self._write(f"... {self.done}/{self.total} done, running {self._running_text()}, "
                        f"elapsed {format_duration(self.elapsed())}, ETA {self.eta()}\n")

    def close(self) -> None:
        if self.interactive:
            self._draw()
            self.stream.write("\n")
            self.stream.flush()

    # -- numbers ------------------------------------------------------------------------------
    def elapsed(self) -> float:
        return self.clock() - self.start

    def eta(self) -> str:
        if self.done == 0:
            return "?"
        if self.done >= self.total:
            return "0s"
        return format_duration(self.elapsed() / self.done * (self.total - self.done))

    # -- drawing ------------------------------------------------------------------------------
    def bar(self, width: int) -> str:
        """The one-line bar, at most ``width`` characters."""
        fraction = self.done / self.total if self.total else 1.0
        cells = 24
        filled = int(round(fraction * cells))
        failed = f", {self.failed} failed" if self.failed else ""
        text = (f"[{'#' * filled}{'.' * (cells - filled)}] {self.done}/{self.total} {fraction:4.0%}{failed}  "
                f"{format_duration(self.elapsed())} elapsed, ETA {self.eta()}")
        if self.running:
            text += f"  running {self._running_text()}"
        return text if len(text) <= width else text[: max(0, width - 3)] + "..."

    def _running_text(self) -> str:
        more = f" (+{len(self.running) - 1})" if len(self.running) > 1 else ""
        return f"{self.running[0]}{more}" if self.running else "nothing"

    def _draw(self) -> None:
        if not self.interactive:
            return
        width = shutil.get_terminal_size((100, 20)).columns - 1
        self.stream.write("\r\x1b[2K" + self.bar(width))
        self.stream.flush()

    def _print_above(self, line: str) -> None:
        self.stream.write("\r\x1b[2K" + line + "\n")

    def _write(self, text: str) -> None:
        self.stream.write(text)
        self.stream.flush()
        self._last_line = self.clock()
