"""Where the runs of a sweep execute, behind the standard ``concurrent.futures`` interface:
this process (one worker), a pool of local processes (default), or a Dask cluster (extra
``dask``: ``Client.get_executor()``).

``open_pool`` yields a Pool: ``submit(fn, arg)`` returns a ``concurrent.futures.Future``,
``slots`` is how many runs to keep in flight, ``abort()`` stops everything at once (Ctrl-C).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import time
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from typing import Any, Callable, Iterator, Optional


def cpu_count() -> int:
    """CPUs this process may use."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


class InProcessExecutor(Executor):
    """Runs each call in ``submit`` itself, in this process (``--workers 1``): simplest to
    debug, and Ctrl-C reaches the run directly. Exceptions go into the future; a
    KeyboardInterrupt propagates."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:  # type: ignore[override]
        future: Future = Future()
        future.set_running_or_notify_cancel()
        try:
            future.set_result(fn(*args, **kwargs))
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # SystemExit from the call too: it belongs to the future
            future.set_exception(exc)
        return future


#: how often a worker's watchdog checks that the driver is still its parent (seconds)
WATCHDOG_INTERVAL = 0.5
_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def _init_worker(parent: int, quiet_plugins: bool = False) -> None:
    """Worker initializer: Ctrl-C is the parent's to handle (it terminates the workers), and
    the worker ends itself when the parent ``parent`` dies, even by SIGKILL: at once on Linux
    (the kernel's parent-death signal), else within ``WATCHDOG_INTERVAL`` (a watchdog thread;
    it runs while a long run is in the core, which releases the GIL). With ``quiet_plugins``
    (the parent printed the plugin warnings already) the worker prints them no more
    (``SPARSECOORD_QUIET_PLUGINS``: the registry it builds still records them)."""
    if quiet_plugins:
        from sparsecoord.plugins import QUIET_VARIABLE

        os.environ[QUIET_VARIABLE] = "1"
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _kill_me_with_parent()
    if os.getppid() != parent:  # the parent died before the signal was asked for
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), name="sparsecoord-watchdog", daemon=True).start()


def _kill_me_with_parent() -> None:
    """Linux: SIGKILL this process when its parent dies. Strictly, when the parent's thread
    that started it ends: the pool starts its 'spawn' workers in ``submit``, from the sweep's
    main thread (no ``max_tasks_per_child``, whose replacements the pool's own thread starts)."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError):  # no prctl: the watchdog alone
        pass


def _watch_parent(parent: int) -> None:
    while True:
        if os.getppid() != parent:  # reparented: the driver is gone
            os._exit(1)
        time.sleep(WATCHDOG_INTERVAL)


class LocalProcessExecutor(ProcessPoolExecutor):
    """A process pool whose workers are started fresh ('spawn': no state inherited from the
    parent's threads), ignore Ctrl-C, end when this process dies and repeat none of the plugin
    warnings this process printed, with ``terminate`` to stop running work at once.
    ``start_method`` 'fork' (``can_fork``) starts them as copies of this process instead, with
    what it has imported: only safe while this process runs no other thread."""

    def __init__(self, workers: int, start_method: str = "spawn"):
        from sparsecoord.plugins import warnings_printed

        # the plugin warnings are printed once per command: by this process, when it has
        # built the registry already (the sweep resolved its learners and games), not by each worker
        super().__init__(max_workers=workers, mp_context=multiprocessing.get_context(start_method),
                         initializer=_init_worker, initargs=(os.getpid(), warnings_printed()))

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:  # type: ignore[override]
        # Workers are started here. They would take a Ctrl-C to the terminal's process group
        # during their start-up, before their initializer ignores it, and print a traceback:
        # they start with SIGINT blocked instead (a blocked mask survives exec), and this
        # process gets a Ctrl-C pressed meanwhile as soon as it unblocks.
        blocked = hasattr(signal, "pthread_sigmask")
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT}) if blocked else None
        try:
            return super().submit(fn, *args, **kwargs)
        finally:
            if blocked:
                signal.pthread_sigmask(signal.SIG_SETMASK, previous)

    def terminate(self) -> None:
        processes = list((getattr(self, "_processes", None) or {}).values())
        self.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(timeout=5)


def can_fork() -> bool:
    """True where a worker can be started as a copy of this process (Linux, no other thread
    running: a copy would inherit any lock another thread holds)."""
    return (sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()
            and threading.active_count() == 1)


class Pool:
    """An executor plus what the sweep driver needs to know about it."""

    def __init__(self, executor: Executor, description: str, slots: int,
                 restart: Optional[Callable[[], Executor]] = None,
                 abort: Optional[Callable[[], None]] = None):
        self.executor = executor
        self.description = description
        self.slots = slots
        self._restart = restart
        self._abort = abort

    def submit(self, fn: Callable[[Any], Any], arg: Any) -> Future:
        """``fn(arg)`` on the executor; a local pool broken by a dead worker is replaced once."""
        try:
            return self.executor.submit(fn, arg)
        except BrokenProcessPool:
            if self._restart is None:
                raise
            self.executor = self._restart()
            return self.executor.submit(fn, arg)

    def abort(self) -> None:
        """Cancels pending work and stops running work as far as the executor allows."""
        if self._abort is not None:
            self._abort()
        else:
            self.executor.shutdown(wait=False, cancel_futures=True)


@contextmanager
def open_pool(workers: Optional[int] = None, dask: Optional[str] = None, runs: Optional[int] = None) -> Iterator[Pool]:
    """A Pool: Dask when ``dask`` is an address or 'local', else ``workers`` local processes
    (default the CPU count, never more than ``runs``), or this process for one worker."""
    if workers is not None and workers < 1:
        raise ValueError(f"--workers must be an integer >= 1, got {workers}")
    if dask:
        with _dask_pool(dask, workers) as pool:
            yield pool
        return
    count = workers if workers is not None else cpu_count()
    if runs is not None:
        count = max(1, min(count, runs))
    if count == 1:
        yield Pool(InProcessExecutor(), "this process (1 worker)", slots=1)
        return
    with _process_pool(count) as pool:
        yield pool


@contextmanager
def _process_pool(count: int) -> Iterator[Pool]:
    holder = {"executor": LocalProcessExecutor(count)}

    def restart() -> Executor:
        holder["executor"].shutdown(wait=False, cancel_futures=True)
        holder["executor"] = LocalProcessExecutor(count)
        return holder["executor"]

    def abort() -> None:
        holder["executor"].terminate()

    # two runs in flight per worker: a worker that finishes starts its next run at once, while
    # this process stores the finished one (curves compressed and flushed to disk)
    pool = Pool(holder["executor"], f"{count} local worker processes", slots=2 * count, restart=restart,
                abort=abort)
    try:
        yield pool
    finally:
        holder["executor"].shutdown(wait=True, cancel_futures=True)


@contextmanager
def _dask_pool(address: str, workers: Optional[int]) -> Iterator[Pool]:
    try:
        from distributed import Client, LocalCluster
    except ImportError as exc:
        raise ImportError("--dask needs the 'dask' extra: pip install 'sparsecoord[dask]'") from exc
    cluster = None
    if address == "local":
        count = workers if workers is not None else cpu_count()
        cluster = LocalCluster(n_workers=count, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    else:
        try:
            client = Client(address, timeout=30)
        except (OSError, TimeoutError) as exc:
            raise ValueError(f"--dask: cannot connect to a Dask scheduler at {address!r} ({exc}); "
                             "give its address (tcp://host:8786) or 'local'") from None
    try:
        threads = sum(client.nthreads().values()) or 1
        executor = client.get_executor(pure=False)
        where = "a local Dask cluster" if cluster is not None else f"the Dask cluster at {address}"
        pool = Pool(executor, f"{where} ({threads} worker threads)", slots=2 * threads,
                    abort=lambda: executor.shutdown(wait=False))
        yield pool
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
