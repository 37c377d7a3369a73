"""SIGTERM to a ``sparsecoord bench`` driver stops the sweep like Ctrl-C, and its worker
processes never outlive it, even when it is killed with SIGKILL (Linux: uses /proc)."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from sparsecoord.experiments import bench
from sparsecoord.cli import main

from conftest import default_sigint

TINY = ["--episodes", "100", "--eval-episodes", "20", "--set", "sampling_episodes=50"]
STARTUP = 180  # seconds allowed for a driver to finish its first run (the editable install may rebuild the core)


def start_bench(out, workers):
    """A long sweep (runs of about a second each) in a new session, as a service manager starts it."""
    command = [sys.executable, "-c", "import sys; from sparsecoord.cli import main; sys.exit(main())",
               "bench", "--learners", "ddl", "--games", "CMU", "--runs", "60", "--eval-episodes", "0",
               "--workers", str(workers), "--out", str(out), "--no-report"]
    return subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=default_sigint)


def finished_runs(out):
    path = out / "runs.jsonl"
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.endswith("}")]


def wait_for_a_finished_run(proc, out):
    deadline = time.monotonic() + STARTUP
    while not finished_runs(out):
        assert proc.poll() is None, proc.communicate()[1]
        assert time.monotonic() < deadline, "no run finished"
        time.sleep(0.05)


def _stat(pid):
    """(state, parent pid, start time) of a live process, or None."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rpartition(")")[2].split()
    except (FileNotFoundError, ProcessLookupError):
        return None
    return fields[0], int(fields[1]), int(fields[19])


def workers_of(pid):
    """The pool's worker processes (children of ``pid`` running multiprocessing's spawn_main),
    as (pid, start time) so that a reused pid is not taken for a survivor."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        stat = _stat(entry)
        if stat is None or stat[1] != pid:
            continue
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmdline = f.read()
        except OSError:
            continue
        if b"spawn_main" in cmdline:
            found.append((int(entry), stat[2]))
    return found


def alive(processes):
    """Those of ``processes`` still running (a zombie waiting to be reaped has ended)."""
    out = []
    for pid, started in processes:
        stat = _stat(pid)
        if stat is not None and stat[2] == started and stat[0] != "Z":
            out.append((pid, started))
    return out


def gone_within(processes, seconds):
    deadline = time.monotonic() + seconds
    while alive(processes) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not alive(processes)


def cleanup(proc, processes=()):
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    for pid, _ in alive(processes):
        os.kill(pid, signal.SIGKILL)


# -- SIGTERM: like Ctrl-C -----------------------------------------------------------------------
@pytest.mark.parametrize("workers", [2, 1])
def test_sigterm_to_the_driver_alone_keeps_finished_runs_and_stops_the_workers(tmp_path, workers):
    out = tmp_path / "r"
    proc = start_bench(out, workers)
    pool = []
    try:
        wait_for_a_finished_run(proc, out)
        pool = workers_of(proc.pid)
        assert len(pool) == (workers if workers > 1 else 0)
        sent = time.monotonic()
        os.kill(proc.pid, signal.SIGTERM)  # the driver only, not its process group
        stdout, stderr = proc.communicate(timeout=10)
        exited = time.monotonic() - sent
        assert gone_within(pool, 3)
    finally:
        cleanup(proc, pool)
    assert proc.returncode == 130, stderr
    assert exited < 5
    kept = [r for r in finished_runs(out) if r["status"] == "ok"]
    runs = "1 run" if len(kept) == 1 else f"{len(kept)} runs"
    assert kept and f"interrupted: {runs} finished and 0 failed" in stdout, stdout
    assert "Traceback" not in stderr


def test_the_sigterm_handler_is_installed_only_during_the_sweep(tmp_path, capsys, monkeypatch):
    before = signal.getsignal(signal.SIGTERM)
    during = []
    real = bench.execute_run

    def terminated_on_third(spec):
        during.append(signal.getsignal(signal.SIGTERM))
        if len(during) == 3:
            os.kill(os.getpid(), signal.SIGTERM)
        return real(spec)

    monkeypatch.setattr(bench, "execute_run", terminated_on_third)
    args = ["bench", "--learners", "ddl", "--games", "TTG", "--runs", "4", *TINY, "--out", str(tmp_path / "r"),
            "--no-report", "--workers", "1"]
    assert main(args) == 130
    assert "interrupted: 2 runs finished" in capsys.readouterr().out
    assert during[0] is not before
    assert signal.getsignal(signal.SIGTERM) is before


# -- the driver killed: the workers follow --------------------------------------------------------
def test_workers_end_when_the_driver_is_killed(tmp_path):
    out = tmp_path / "r"
    proc = start_bench(out, 2)
    pool = []
    try:
        wait_for_a_finished_run(proc, out)
        pool = workers_of(proc.pid)
        assert len(pool) == 2
        os.kill(proc.pid, signal.SIGKILL)  # no chance to clean up
        proc.wait(timeout=5)
        assert gone_within(pool, 3), f"workers left running: {alive(pool)}"
    finally:
        cleanup(proc, pool)


ORPHAN = """
import os, subprocess, sys
child = subprocess.Popen([sys.executable, "-c", sys.argv[1], str(os.getpid())])
print(child.pid, flush=True)
child.wait()
"""

WATCHED = textwrap.dedent("""
    import sys, threading, time
    from sparsecoord.experiments.executors import _watch_parent
    threading.Thread(target=_watch_parent, args=(int(sys.argv[1]),), daemon=True).start()
    print("watching", flush=True)
    time.sleep(60)
""")


def test_without_a_parent_death_signal_the_watchdog_ends_an_orphaned_worker():
    """The portable fallback alone (no prctl): a process whose parent is killed exits by itself."""
    proc = subprocess.Popen([sys.executable, "-c", ORPHAN, WATCHED], stdout=subprocess.PIPE, text=True,
                            start_new_session=True)
    child = []
    try:
        pid = int(proc.stdout.readline())
        child = [(pid, _stat(pid)[2])]
        for line in proc.stdout:  # the editable install may print its rebuild first
            if line.strip() == "watching":
                break
        else:
            raise AssertionError("the watched process did not start")
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=5)
        assert gone_within(child, 3), "the orphan is still running"
    finally:
        cleanup(proc, child)
