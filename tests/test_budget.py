"""Time budgets: a run past its time_limit stops with TimeLimitExceeded, in the core's loops
and in a pure-Python learner alike; the CLI reports it and bench records it and goes on."""

import json
import signal
import time

import pytest

import sparsecoord
from sparsecoord.budget import TimeLimitExceeded
from sparsecoord.cli import main


class Spinner(sparsecoord.Learner):
    """Never finishes: a pure-Python loop (a livelocked greedy policy, say)."""

    name = "spinner"

    def run(self, game, **kwargs):
        while True:
            time.sleep(0.001)


@pytest.mark.parametrize("learner", ["ddl", "cq", Spinner])
def test_a_run_past_its_time_limit_is_stopped(learner):
    started = time.monotonic()
    with pytest.raises(TimeLimitExceeded, match="stopped at its time limit of 0.3 s"):
        sparsecoord.train(learner, "CMU", episodes=10**8, time_limit=0.3)
    assert time.monotonic() - started < 10  # a liveness bound, not a timing
    assert signal.getsignal(signal.SIGALRM) in (signal.SIG_DFL, None)
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


def test_a_run_within_its_time_limit_is_unchanged():
    limited = sparsecoord.train("ddl", "TTG", seed=1, episodes=200, eval_episodes=5, time_limit=60)
    assert limited == sparsecoord.train("ddl", "TTG", seed=1, episodes=200, eval_episodes=5)


@pytest.mark.parametrize("bad, error", [(0, ValueError), (-1.0, ValueError), (float("nan"), ValueError),
                                        (float("inf"), ValueError), ("5", TypeError), (True, TypeError)])
def test_time_limits_are_positive_numbers_of_seconds(bad, error):
    with pytest.raises(error, match="time_limit must be a number of seconds"):
        sparsecoord.train("ddl", "TTG", episodes=1, eval_episodes=1, time_limit=bad)


def test_the_cli_reports_a_stopped_run_on_one_line(capsys):
    assert main(["run", "ddl", "CMU", "--episodes", "100000000", "--time-limit", "0.3"]) == 2
    assert capsys.readouterr().err == "sparsecoord: error: ddl on CMU stopped at its time limit of 0.3 s\n"


def bench(out, *options):
    return main(["bench", "--learners", "ddl", "--games", "TTG,CMU", "--runs", "1", "--eval-episodes", "5",
                 "--workers", "1", "--out", str(out), "--no-report", "--set", "sampling_episodes=50", *options])


def statuses(out):
    return [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]


def test_bench_records_runs_past_the_limit_as_failed_and_goes_on(tmp_path, capsys):
    assert bench(tmp_path / "quick", "--episodes", "200", "--time-limit", "60") == 0
    assert [r["status"] for r in statuses(tmp_path / "quick")] == ["ok", "ok"]
    assert bench(tmp_path / "slow", "--episodes", "100000000", "--time-limit", "0.3") == 0
    records = statuses(tmp_path / "slow")
    assert [r["status"] for r in records] == ["error", "error"]
    assert all(r["error"]["type"] == "TimeLimitExceeded" for r in records)
    assert "2 failed" in capsys.readouterr().out
    assert bench(tmp_path / "bad", "--episodes", "200", "--time-limit", "-1") == 2
    assert "--time-limit must be a number of seconds in (0, 1000000000], got -1.0" in capsys.readouterr().err
