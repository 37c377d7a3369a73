"""A run's episode counter (sparsecoord.watch): what the core and Python learners report, and
what a watcher on another thread sees while the run goes on."""

import io
import threading
import time

import numpy as np
import pytest

from sparsecoord import Learner, RunResult, _core, make_game, train
from sparsecoord.results import episode_table, evaluation_summary
from sparsecoord.watch import Snapshot, check_interval, line_writer, report, watching


def watched(run, interval=0.01):
    """Runs ``run()`` under a watcher and returns what it saw."""
    seen = []
    with watching(seen.append, interval):
        run()
    return seen


def test_identification_reports_the_agents_it_has_done():
    # MTGA's fixed-point state distances take a second or two here: a watcher sees
    # identification, not sampling
    seen = watched(lambda: train("mtga", "rooms-10x10-a4-s0", seed=1, episodes=0, eval_episodes=0,
                                 sampling_episodes=20, distance="fixed_point"))
    identification = [s for s in seen if s.phase == "identification"]
    assert identification and all(s.total == 4 and 0 <= s.done <= 4 for s in identification)


def test_core_learning_reports_each_phase_with_its_episode_budget():
    game = make_game("CMU", rho=0.8, sigma=-10.0)
    seen = watched(lambda: train("ddl-ni", game, seed=3, episodes=3_000, eval_episodes=400))
    phases = {s.phase for s in seen}
    assert phases & {"sampling", "learning", "evaluation"}, phases
    totals = {s.phase: s.total for s in seen if s.phase != "idle"}
    assert totals.get("sampling", 500) == 500
    assert totals.get("learning", 3_000) == 3_000
    assert totals.get("evaluation", 400) == 400
    for s in seen:
        assert 0 <= s.done <= s.total
    learning = [s.done for s in seen if s.phase == "learning"]
    assert learning == sorted(learning)


def test_watching_sees_the_counter_move_while_the_core_holds_the_thread():
    game = make_game("CMU", rho=0.8, sigma=-10.0)
    seen = watched(lambda: train("ddl-ni", game, seed=5, episodes=4_000, eval_episodes=0), interval=0.005)
    learning = {s.done for s in seen if s.phase == "learning"}
    assert len(learning) >= 2  # not one value read after the run: the core released the thread


def test_slot_is_reset_after_a_watch_and_untouched_without_one():
    slot = _core.thread_progress()
    watched(lambda: train("ddl", "TTG", seed=1, episodes=50, eval_episodes=5))
    assert (slot.phase, slot.done, slot.total) == ("idle", 0, 0)


def test_a_slot_belongs_to_its_thread():
    mine = _core.thread_progress()
    report("learning", 3, 10)
    other = {}

    def look():
        other["slot"] = _core.thread_progress()

    thread = threading.Thread(target=look)
    thread.start()
    thread.join()
    assert (mine.phase, mine.done, mine.total) == ("learning", 3, 10)
    assert (other["slot"].phase, other["slot"].done) == ("idle", 0)
    mine.reset()


class SlowPythonLearner(Learner):
    """Sleeps through its episodes, reporting each one."""

    name = "slow-python"
    parameters = ()

    def run(self, game, *, seed, episodes, eval_episodes, params):
        for e in range(episodes):
            time.sleep(0.002)
            report("learning", e + 1, episodes)
        curves, evaluation = empty_table(episodes, game.n_agents), empty_table(eval_episodes, game.n_agents)
        summary = dict(evaluation_summary(evaluation))
        summary["augmented_states"] = [0] * game.n_agents
        return RunResult(self.name, game.name, seed, {}, curves, evaluation, summary)


def empty_table(episodes, agents):
    return episode_table({"length": np.zeros(episodes, np.int64),
                          **{k: np.zeros((episodes, agents)) for k in ("steps", "reward", "collisions", "reached")}})


def test_a_python_learner_reports_through_the_same_counter():
    seen = watched(lambda: train(SlowPythonLearner, "TTG", episodes=60, eval_episodes=0))
    learning = [s for s in seen if s.phase == "learning"]
    assert learning and all(s.total == 60 for s in learning)
    assert 0 < max(s.done for s in learning) <= 60


@pytest.mark.parametrize("phase, done, total, message", [
    ("training", 1, 2, "phase must be 'sampling', 'identification', 'learning', 'evaluation' or 'idle'"),
    ("learning", 3, 2, "done must be in [0, total=2], got 3"),
    ("learning", -1, 2, "done must be in [0, total=2], got -1"),
    ("learning", 0, -5, "total must be >= 0, got -5"),
])
def test_report_refuses_what_cannot_be_progress(phase, done, total, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        report(phase, done, total)


@pytest.mark.parametrize("value, error", [(-1, ValueError), (float("nan"), ValueError), (float("inf"), ValueError),
                                          ("5", TypeError), (True, TypeError)])
def test_intervals_are_checked(value, error):
    with pytest.raises(error, match="--progress"):
        check_interval(value)


def test_interval_zero_watches_nothing():
    """No watcher thread at all, whatever the block takes (a positive interval starts one)."""
    import threading

    def watchers():
        return [t for t in threading.enumerate() if t.name == "sparsecoord-progress"]

    calls = []
    with watching(calls.append, 0):
        assert watchers() == []
    with watching(calls.append, 3600):
        assert len(watchers()) == 1
    assert watchers() == [] and calls == []


def test_snapshots_read_as_a_progress_line():
    # the episode or agent under way, counted from 1 (4,200 done: the 4,201st runs)
    assert Snapshot("learning", 4200, 10000, 12.2).describe() == "learning, episode 4,201 of 10,000 (12 s)"
    assert Snapshot("idle", 0, 0, 3.0).describe() == "running (3 s)"
    assert Snapshot("identification", 0, 8, 40.0).describe() == "identification, agent 1 of 8 (40 s)"
    assert Snapshot("identification", 3, 8, 40.0).describe() == "identification, agent 4 of 8 (40 s)"
    assert Snapshot("learning", 10000, 10000, 50.0).describe() == "learning, episode 10,000 of 10,000 (50 s)"
    assert Snapshot("evaluation", 0, 0, 2.0).describe() == "evaluation (2 s)"
    out = io.StringIO()
    line_writer("ddl on CMU", out)(Snapshot("evaluation", 7, 1000, 1.0))
    assert out.getvalue() == "ddl on CMU: evaluation, episode 8 of 1,000 (1 s)\n"


# -- the command line: `run` and `bench` print an episode counter for slow runs (issue 11) -----
from sparsecoord.cli import main


def progress_lines(err, label):
    return [line for line in err.splitlines() if line.startswith(f"{label}: ") and "episode" in line]


def test_run_prints_episode_counters_on_stderr_while_it_lasts(capfd):
    assert main(["run", "ddl-ni", "CMU", "--rho", "0.8", "--episodes", "3000", "--eval-episodes", "50",
                 "--progress", "0.02"]) == 0
    captured = capfd.readouterr()
    lines = progress_lines(captured.err, "ddl-ni on CMU")
    assert lines and all(" of " in line for line in lines)
    assert "ddl-ni on CMU (seed 0): greedy policy" in captured.out  # the summary stays on stdout


def test_quick_runs_print_no_progress_line(capfd):
    assert main(["run", "ddl", "TTG", "--episodes", "20", "--eval-episodes", "5"]) == 0
    assert capfd.readouterr().err == ""


def test_run_refuses_a_bad_progress_interval(capsys):
    assert main(["run", "ddl", "TTG", "--progress", "-2"]) == 2
    assert "--progress must be a number of seconds in [0, 1000000000]" in capsys.readouterr().err


@pytest.mark.parametrize("workers", ["1", "2"])
def test_bench_prints_each_slow_runs_counter_from_its_worker(tmp_path, capfd, workers):
    assert main(["bench", "--learners", "ddl-ni", "--games", "CMU", "--runs", "2", "--episodes", "3000",
                 "--eval-episodes", "20", "--workers", workers, "--out", str(tmp_path), "--no-report",
                 "--progress", "0.02"]) == 0
    err = capfd.readouterr().err
    for run in (0, 1):
        assert progress_lines(err, f"ddl-ni CMU stochastic #{run}"), err[-2000:]
