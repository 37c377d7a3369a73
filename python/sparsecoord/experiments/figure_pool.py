"""Figures drawn while this process does other work: a helper process draws the figures handed
to it, in the order given, and what it has not started when this process asks for the rest
(``finish``) this process draws itself, from the last one back. Each figure is drawn from its
inputs alone (plot.CurveFigure, plot.HeatmapFigure, paper.StoredCurveFigure), so the PNG files
are the same bytes whichever process draws which figure (the tests compare them with serial
drawing).

The helper is started when the drawer is opened (``open_drawer``). On Linux it is a copy
(fork) of this process made once this process has loaded matplotlib and its fonts: it costs
no start-up of its own. Elsewhere it is a new process that loads them (about a second) while
this process goes on. Its pixels owe nothing to the empty drawing that loaded the fonts.
"""

from __future__ import annotations

from concurrent.futures import Future
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterator, List, Optional, Set, Tuple

from sparsecoord.experiments.executors import LocalProcessExecutor, can_fork, cpu_count


class FigureDrawer:
    """Draws figures in ``helpers`` helper processes and in this one; 0 helpers: all here,
    at ``finish``."""

    def __init__(self, helpers: int):
        if helpers < 0:
            raise ValueError(f"helpers must be an integer >= 0, got {helpers}")
        self._executor: Optional[LocalProcessExecutor] = None
        self._handed: List[Tuple[Any, Future]] = []
        self._here: List[Any] = []
        self.helpers = helpers
        self.drawn_here = 0  # figures this process drew (the others: the helpers)
        self.undrawn: Set[Path] = set()  # figures that found nothing to draw (their draw said False)
        if helpers:
            self._executor = _start_helpers(helpers)

    def submit(self, figure: Any) -> None:
        """Draws ``figure`` (anything with ``path``, ``kept()`` and ``draw()`` that pickles:
        plot.CurveFigure, HeatmapFigure, paper.StoredCurveFigure) unless it is kept (a PNG
        drawn from the same inputs is at its path): in a helper as soon as one is free, or
        here at ``finish``. A figure whose ``draw`` returns False is listed in ``undrawn``."""
        if figure.kept():
            return
        if self._executor is not None:
            try:
                self._handed.append((figure, self._executor.submit(_draw, figure)))
                return
            except BrokenProcessPool:  # the helper died: this process draws the rest
                self._executor = None
        self._here.append(figure)

    def finish(self) -> None:
        """Every figure submitted is on disk when this returns: this process draws, from the
        last one back, those no helper has started (the helpers take them from the first one
        on), then waits for the helpers'. A helper's error is raised here, as drawing here
        would raise it."""
        here, self._here = self._here, []
        for figure in here:
            self._draw_here(figure)
        handed, self._handed = self._handed, []
        for figure, future in reversed(handed):
            if future.cancel():  # not started yet: drawn here while the helpers draw theirs
                self._draw_here(figure)
        for figure, future in handed:
            if future.cancelled():
                continue
            try:
                drew = future.result()
            except BrokenProcessPool:  # the helper died (killed, out of memory): drawn here instead
                self._draw_here(figure)
                continue
            if drew is False:
                self.undrawn.add(figure.path)

    def _draw_here(self, figure: Any) -> None:
        if figure.draw() is False:
            self.undrawn.add(figure.path)
        self.drawn_here += 1

    def close(self, *, abort: bool = False) -> None:
        """Ends the helpers (at once with ``abort``: work in progress is dropped)."""
        if self._executor is None:
            return
        if abort:
            self._executor.terminate()
        else:
            self._executor.shutdown(wait=True, cancel_futures=True)
        self._executor = None


def drawing_helpers(workers: Optional[int] = None) -> int:
    """How many helper processes draw beside this one: one fewer than the processes the
    command may use (``workers``, default the CPUs; 0 with one)."""
    return max(0, min(cpu_count(), workers or cpu_count()) - 1)


@contextmanager
def open_drawer(helpers: Optional[int] = None) -> Iterator[FigureDrawer]:
    """A FigureDrawer with ``helpers`` helper processes (default ``drawing_helpers()``), ended
    on leaving (at once on an error or Ctrl-C)."""
    drawer = FigureDrawer(drawing_helpers() if helpers is None else helpers)
    try:
        yield drawer
    except BaseException:
        drawer.close(abort=True)
        raise
    drawer.close()


def _start_helpers(helpers: int) -> LocalProcessExecutor:
    """Helper processes with matplotlib loaded: on Linux copies of this process, once it has
    loaded matplotlib (it draws too), at no start-up cost of their own; elsewhere new
    processes that load it themselves (a second or so each), started at once."""
    if can_fork():
        _warm_up()
        executor = LocalProcessExecutor(helpers, start_method="fork")
        executor.submit(_warm_up)  # starts them (already warm: nothing more to do)
        return executor
    executor = LocalProcessExecutor(helpers)
    for _ in range(helpers):
        executor.submit(_warm_up)
    return executor


@lru_cache(maxsize=None)  # once per process (a forked helper inherits it done)
def _warm_up() -> None:
    """matplotlib imported and the fonts loaded by drawing an empty learning-curve canvas
    (every plot clears it first: its pixels owe nothing to this)."""
    from sparsecoord.experiments.plot import _CURVE_CANVAS, _pyplot

    _pyplot()
    _CURVE_CANVAS.figure.canvas.draw()


def _draw(figure: Any) -> Any:
    return figure.draw()
