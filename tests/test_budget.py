"""Budgets. Time: a run past its time_limit stops with TimeLimitExceeded, in the core's loops
and in a pure-Python learner alike; the CLI reports it and bench records it and goes on.
Memory: a core run that would create more augmented entries than its max_entries, or keep
more grouped samples than its max_groups, stops with EntryLimitExceeded naming the bound; the
default bounds change nothing on the paper's maps."""

import json
import pickle
import re
import signal
import time

import numpy as np
import pytest

import sparsecoord
from sparsecoord import _core
from sparsecoord.budget import EntryLimitExceeded, TimeLimitExceeded
from sparsecoord.cli import main
from sparsecoord.limits import DEFAULT_MAX_ENTRIES, DEFAULT_MAX_GROUPS, MAX_COUNT
from sparsecoord.watch import report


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
    assert re.fullmatch(r"sparsecoord: error: ddl on CMU stopped at its time limit of 0\.3 s in learning, episode "
                        r"[1-9][\d,]* of 100,000,000\n", capsys.readouterr().err)


def test_the_cli_says_a_run_stopped_in_its_evaluation(capsys):
    assert main(["run", "iql", "TTG", "--episodes", "10", "--eval-episodes", "100000000", "--rho", "0.8",
                 "--time-limit", "0.3"]) == 2
    assert "iql on TTG stopped at its time limit of 0.3 s in evaluation, episode " in capsys.readouterr().err


class Reporting(sparsecoord.Learner):
    """Learns for ever in Python, saying so (sparsecoord.watch.report)."""

    name = "reporting-spinner"

    def run(self, game, *, episodes, **kwargs):
        for done in range(3):
            report("learning", done, episodes)
        while True:
            time.sleep(0.001)


class EvaluatingInTheCore(sparsecoord.Learner):
    """Learns nothing, then evaluates its greedy policy in the core for a very long time."""

    name = "core-evaluation"

    def run(self, game, *, eval_episodes, **kwargs):
        report("learning", 0, 0)
        q = np.zeros((game.n_agents, game.n_states[0], 4))
        sparsecoord.Policy.from_q_tables(game, q).evaluate(game, episodes=eval_episodes)
        raise AssertionError("the evaluation should not have finished")


@pytest.mark.parametrize("learner, kwargs, phase, where", [
    ("ddl", {"episodes": 10**8}, "learning", "in learning, episode "),
    ("iql", {"episodes": 5, "eval_episodes": 10**8}, "evaluation", "in evaluation, episode "),
    (Reporting, {"episodes": 10}, "learning", "in learning, episode 3 of 10"),
    (EvaluatingInTheCore, {"episodes": 0, "eval_episodes": 10**8}, "evaluation", "in evaluation, episode "),
    (Spinner, {}, "idle", "before it reported a phase (a Python learner reports its own: sparsecoord.watch.report)"),
])
def test_a_stopped_run_says_which_phase_it_was_in(learner, kwargs, phase, where):
    with pytest.raises(TimeLimitExceeded) as info:
        sparsecoord.train(learner, sparsecoord.make_game("CMU", rho=0.8), time_limit=0.3, **kwargs)
    error = info.value
    assert f"stopped at its time limit of 0.3 s {where}" in str(error)
    assert error.phase == phase and 0 <= error.done <= error.total
    copied = pickle.loads(pickle.dumps(error))  # bench's workers hand it over to the parent process
    assert (str(copied), copied.phase, copied.done, copied.total) == (str(error), phase, error.done, error.total)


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


# -- the memory bound: max_entries ------------------------------------------------------------
ENTRY_LEARNERS = ("ddl", "ddl-ni", "cq", "mtga", "jsq")


def ttg():
    return sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0, max_steps=2000)


@pytest.mark.parametrize("learner", ENTRY_LEARNERS)
def test_every_learner_that_creates_entries_declares_the_bound(learner):
    declared = {p.name: p for p in sparsecoord.get_learner(learner).parameters}
    bound = declared["max_entries"]
    assert (bound.kind, bound.default, bound.low, bound.high) == ("int", DEFAULT_MAX_ENTRIES, 1, MAX_COUNT)


def test_independent_learners_create_no_entries_and_declare_no_bound():
    assert "max_entries" not in {p.name for p in sparsecoord.get_learner("iql").parameters}


def test_the_core_and_python_agree_on_the_default_bound():
    assert _core.LearningConfig().max_entries == DEFAULT_MAX_ENTRIES


@pytest.mark.parametrize("learner", ENTRY_LEARNERS)
def test_a_run_past_max_entries_is_refused_naming_the_bound(learner):
    with pytest.raises(EntryLimitExceeded) as refused:
        sparsecoord.train(learner, ttg(), episodes=200, eval_episodes=5, max_entries=1)
    assert isinstance(refused.value, RuntimeError)
    message = str(refused.value)
    assert message.startswith(f"{learner} on TTG: learning would create more than max_entries=1 augmented "
                              "entries (summed over the 2 agents) in episode "), message
    assert " of 200; raise max_entries (about 250 bytes of peak memory each) or use fewer agents" in message


@pytest.mark.parametrize("learner", ["mtga", "jsq"])
def test_the_bound_allows_exactly_max_entries_and_changes_nothing_below_it(learner):
    free = sparsecoord.train(learner, ttg(), seed=3, episodes=100, eval_episodes=5)
    created = sum(free.summary["augmented_entries"])
    bounded = sparsecoord.train(learner, ttg(), seed=3, episodes=100, eval_episodes=5, max_entries=created)
    assert bounded.curves.keys() == free.curves.keys()
    assert all((bounded.curves[k] == free.curves[k]).all() for k in free.curves)
    assert bounded.summary["augmented_entries"] == free.summary["augmented_entries"]
    with pytest.raises(EntryLimitExceeded, match=f"more than max_entries={created - 1} "):
        sparsecoord.train(learner, ttg(), seed=3, episodes=100, eval_episodes=5, max_entries=created - 1)


def test_the_default_bound_cannot_refuse_on_the_paper_maps():
    """An agent's augmented state is its own state and, per other agent, that agent's state or
    nothing: a run creates at most agents x cells x (cells + 1)^(agents - 1) entries."""
    built_in = [e.name for e in sparsecoord.registry().games.values() if e.source.plugin == "games"]
    assert len(built_in) >= 11
    for name in built_in:
        layout = sparsecoord.make_game(name).layout
        n, cells = layout.n_agents, layout.n_states
        assert n * cells * (cells + 1) ** (n - 1) < DEFAULT_MAX_ENTRIES, name


@pytest.mark.parametrize("learner", ["mtga", "jsq"])
def test_a_default_run_on_the_largest_joint_state_of_the_paper_finishes(learner):
    game = sparsecoord.make_game("NTU", rho=0.8, sigma=-10.0)  # 4 agents: the most joint states
    summary = sparsecoord.train(learner, game, episodes=2000, eval_episodes=20).summary
    assert 0 < sum(summary["augmented_entries"]) < DEFAULT_MAX_ENTRIES // 1000  # far inside the bound
    assert summary["reached"] == [1.0] * 4  # and the run did its job


@pytest.mark.parametrize("bad", [0, -1])
def test_the_bound_is_at_least_one(bad):
    with pytest.raises(ValueError, match=r"max_entries must be an integer in \[1, 1000000000\], got"):
        sparsecoord.train("jsq", "TTG", episodes=1, eval_episodes=1, max_entries=bad)


@pytest.mark.parametrize("bad", [1.5, 1e6, "1000", True])
def test_the_bound_is_an_integer(bad):
    with pytest.raises(TypeError, match=r"max_entries must be an integer in \[1, 1000000000\], got"):
        sparsecoord.train("mtga", "TTG", episodes=1, eval_episodes=1, max_entries=bad)


@pytest.mark.parametrize("text", ["0", "1.5", "many"])
def test_the_cli_refuses_a_bad_bound_on_one_line(capsys, text):
    assert main(["run", "ddl", "TTG", "--set", f"max_entries={text}"]) == 2
    assert capsys.readouterr().err == (f"sparsecoord: error: max_entries must be an integer in [1, 1000000000], "
                                       f"got '{text}'\n")


def test_the_core_refuses_a_bound_below_one_too():
    config = _core.BaselineConfig()
    config.learning.max_entries = 0
    with pytest.raises(ValueError, match="max_entries must be >= 1, got 0"):
        _core.run_joint(ttg()._core, config, 0)


def test_the_cli_reports_a_refused_run_on_one_line_without_a_traceback(capsys):
    assert main(["run", "jsq", "TTG", "--episodes", "100", "--set", "max_entries=5", "--progress", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sparsecoord: error: jsq on TTG: learning would create more than max_entries=5 "
                          "augmented entries"), err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_bench_records_a_refused_run_as_failed(tmp_path, capsys):
    assert bench(tmp_path / "bounded", "--episodes", "200", "--set", "max_entries=1") == 0
    records = statuses(tmp_path / "bounded")
    assert [r["error"]["type"] for r in records] == ["EntryLimitExceeded", "EntryLimitExceeded"]
    assert "raise max_entries" in records[0]["error"]["message"]


# -- the memory bound on samples: max_groups -------------------------------------------------
SAMPLING_LEARNERS = ("ddl", "ddl-ni", "mtga")


@pytest.mark.parametrize("learner", SAMPLING_LEARNERS)
def test_every_learner_that_samples_declares_the_sample_bound(learner):
    bound = {p.name: p for p in sparsecoord.get_learner(learner).parameters}["max_groups"]
    assert (bound.kind, bound.default, bound.low, bound.high) == ("int", DEFAULT_MAX_GROUPS, 1, MAX_COUNT)


@pytest.mark.parametrize("learner", ["cq", "iql", "jsq"])
def test_learners_that_do_not_sample_declare_no_sample_bound(learner):
    assert "max_groups" not in {p.name for p in sparsecoord.get_learner(learner).parameters}


def test_the_core_and_python_agree_on_the_default_sample_bound():
    assert _core.SamplingConfig().max_groups == DEFAULT_MAX_GROUPS


@pytest.mark.parametrize("learner", SAMPLING_LEARNERS)
def test_a_run_past_max_groups_is_refused_naming_the_bound(learner):
    with pytest.raises(EntryLimitExceeded) as refused:
        sparsecoord.train(learner, ttg(), episodes=20, eval_episodes=1, max_groups=1)
    message = str(refused.value)
    assert message.startswith(f"{learner} on TTG: sampling would keep more than max_groups=1 grouped statistics "
                              "(s_i, a_i, j, s_j), summed over the 2 agents, after "), message
    assert "; raise max_groups (about 105 bytes of peak memory each), lower sampling_episodes" in message


@pytest.mark.parametrize("learner", ["ddl", "ddl-ni", "mtga"])
def test_the_sample_bound_allows_exactly_max_groups_and_changes_nothing_below_it(learner):
    # DDL's continued identification keeps recording while learning: its count includes those steps
    free = sparsecoord.train(learner, ttg(), seed=3, episodes=100, eval_episodes=5)
    kept = free.summary["sampled_groups"]
    assert kept > 0
    bounded = sparsecoord.train(learner, ttg(), seed=3, episodes=100, eval_episodes=5, max_groups=kept)
    assert all((bounded.curves[k] == free.curves[k]).all() for k in free.curves)
    assert bounded.summary["sampled_groups"] == kept
    with pytest.raises(EntryLimitExceeded, match=f"more than max_groups={kept - 1} "):
        sparsecoord.train(learner, ttg(), seed=3, episodes=100, eval_episodes=5, max_groups=kept - 1)


def test_the_default_sample_bound_cannot_refuse_on_the_paper_maps():
    """A grouped statistic is (s_i, a_i, j, s_j): at most agents x (agents - 1) x cells^2 x 4."""
    for entry in sparsecoord.registry().games.values():
        if entry.source.plugin != "games":
            continue
        layout = sparsecoord.make_game(entry.name).layout
        n, cells = layout.n_agents, layout.n_states
        assert n * (n - 1) * cells * cells * 4 < DEFAULT_MAX_GROUPS, entry.name


@pytest.mark.parametrize("text", ["0", "-3", "2.5"])
def test_the_cli_refuses_a_bad_sample_bound_on_one_line(capsys, text):
    assert main(["run", "ddl-ni", "TTG", "--set", f"max_groups={text}"]) == 2
    assert capsys.readouterr().err == (f"sparsecoord: error: max_groups must be an integer in [1, 1000000000], "
                                       f"got '{text}'\n")


def test_the_cli_reports_a_refused_sampling_on_one_line(capsys):
    assert main(["run", "mtga", "TTG", "--episodes", "10", "--set", "max_groups=3", "--progress", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sparsecoord: error: mtga on TTG: sampling would keep more than max_groups=3 "), err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_the_core_refuses_a_sample_bound_below_one_too():
    config = _core.DdlConfig()
    config.sampling.max_groups = 0
    with pytest.raises(ValueError, match="max_groups must be >= 1, got 0"):
        _core.run_ddl(ttg()._core, config, 0)


# -- what a run reports about memory ----------------------------------------------------------
def test_the_summary_reports_the_entries_and_the_process_peak_so_far():
    import resource

    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    result = sparsecoord.train("jsq", ttg(), episodes=50, eval_episodes=2)
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    summary = result.summary
    assert summary["augmented_entries"] == [len(k) for k in result.policy.augmented_keys]
    assert before - 0.1 <= summary["process_peak_rss_mb"] <= after + 0.1  # the process's, rounded to 0.1 MB
    changed = dict(summary, process_peak_rss_mb=summary["process_peak_rss_mb"] + 100)
    assert result == sparsecoord.RunResult(**{**vars(result), "summary": changed})  # measured, like timings


def test_the_cli_prints_the_entries_and_the_process_peak(capsys):
    assert main(["run", "jsq", "TTG", "--episodes", "50", "--eval-episodes", "2", "--json", "--progress", "0"]) == 0
    entries = sum(json.loads(capsys.readouterr().out)["summary"]["augmented_entries"])
    assert main(["run", "jsq", "TTG", "--episodes", "50", "--eval-episodes", "2", "--progress", "0"]) == 0
    memory = [line for line in capsys.readouterr().out.splitlines() if line.startswith("  memory: ")]
    assert len(memory) == 1 and memory[0].startswith(f"  memory: {entries:,} augmented entries, process peak ")
    assert memory[0].endswith(" MB resident")


def test_the_cli_prints_the_grouped_samples_of_a_learner_that_samples(capsys):
    args = ["run", "ddl-ni", "TTG", "--episodes", "50", "--eval-episodes", "2", "--progress", "0"]
    assert main(args + ["--json"]) == 0
    summary = json.loads(capsys.readouterr().out)["summary"]
    assert main(args) == 0
    memory = [line for line in capsys.readouterr().out.splitlines() if line.startswith("  memory: ")]
    entries, groups = sum(summary["augmented_entries"]), summary["sampled_groups"]
    assert len(memory) == 1 and groups > 0
    assert memory[0].startswith(f"  memory: {entries:,} augmented entries, {groups:,} grouped samples, process peak ")


# -- every set-up phase obeys the time limit ---------------------------------------------------
@pytest.fixture(scope="module")
def long_snake():
    """A corridor 62,500 cells long: value iteration takes about 8 s on it, so a set-up that
    never polls overruns a 0.3 s limit by far."""
    from conftest import layout_text, snake_rows

    return sparsecoord.parse_layout(layout_text(snake_rows(250, 250)), "snake.txt")


@pytest.mark.parametrize("learner, params", [
    ("iql", {}),  # value iteration
    ("jsq", {}),  # value iteration before the joint tables
    ("ddl", {}),  # value iteration before sampling
    ("cq", {}),  # value iteration before the detector
])
def test_value_iteration_stops_at_the_time_limit(long_snake, learner, params):
    started = time.monotonic()
    with pytest.raises(TimeLimitExceeded, match="stopped at its time limit of 0.3 s"):
        sparsecoord.train(learner, sparsecoord.make_game(long_snake, rho=0.8), episodes=1, time_limit=0.3, **params)
    assert time.monotonic() - started < 5  # a liveness bound: without polling it runs about 8 s


@pytest.mark.parametrize("learner, params", [
    ("iql", {"prior": "solo_q_learning"}), ("jsq", {"prior": "solo_q_learning"}),
    ("ddl", {"knowledge": "solo_q_learning"}), ("mtga", {"knowledge": "solo_q_learning"}),
    ("cq", {"knowledge": "solo_q_learning"}),
])
def test_solo_q_learning_stops_at_the_time_limit(learner, params):
    started = time.monotonic()
    with pytest.raises(TimeLimitExceeded):
        sparsecoord.train(learner, "CMU", episodes=1, time_limit=0.3, solo_episodes=MAX_COUNT, **params)
    assert time.monotonic() - started < 5  # a liveness bound: a billion solo episodes never end


@pytest.mark.parametrize("learner", ["ddl", "ddl-ni", "mtga", "cq"])
def test_a_map_too_large_for_a_learner_is_refused_before_any_set_up(learner):
    rows = ["." * 300 for _ in range(300)]
    rows[0], rows[-1] = "1" + "." * 298 + "a", "2" + "." * 298 + "b"
    game = sparsecoord.make_game(sparsecoord.parse_layout("map:\n" + "\n".join(rows) + "\n", "open.txt"))
    params = {} if learner == "ddl-ni" else {"knowledge": "solo_q_learning", "solo_episodes": MAX_COUNT}
    started = time.monotonic()
    refusal = r"too many states for (sampling|CQ-learning): 90000 \(max 65535\)|at most 10000 states, this one has 90000"
    with pytest.raises(ValueError, match=refusal):
        sparsecoord.train(learner, game, episodes=1, **params)
    assert time.monotonic() - started < 5  # a liveness bound: the set-up would never end


# -- every count and every table is bounded ----------------------------------------------------
def test_the_demo_plays_a_bounded_number_of_episodes(capsys):
    from sparsecoord.demo import MAX_DEMO_EPISODES

    assert main(["demo", "TTG", "--episodes", "10000000000"]) == 2
    captured = capsys.readouterr()
    assert f"episodes must be an integer in [1, {MAX_DEMO_EPISODES}], got 10000000000" in captured.err
    assert captured.out == ""  # refused before the map is drawn


def test_a_replay_of_a_livelocked_policy_stops_at_its_step_bound():
    from sparsecoord.policy import MAX_REPLAY_STEPS

    game = sparsecoord.make_game("TTG", rho=1.0, sigma=0.0, max_steps=50_000)
    run = sparsecoord.train("cq", game, seed=5, episodes=200, eval_episodes=2)
    assert (run.evaluation["length"] == 50_000).all()  # every greedy episode livelocks
    assert len(run.policy.play(game, episodes=2)) == 2  # within the bound
    with pytest.raises(ValueError, match=f"a replay records at most {MAX_REPLAY_STEPS} steps in all"):
        run.policy.play(game, episodes=MAX_REPLAY_STEPS // 50_000 + 1)


def test_mtga_fixed_point_refuses_a_map_whose_state_pairs_would_not_fit_before_sampling():
    from sparsecoord import _core

    side = 101  # 10,201 free cells, one more than the fixed-point distance serves
    rows = ["." * side for _ in range(side)]
    rows[0], rows[-1] = "1" + "." * (side - 2) + "a", "2" + "." * (side - 2) + "b"
    game = sparsecoord.make_game(sparsecoord.parse_layout("map:\n" + "\n".join(rows) + "\n", "open.txt"))
    started = time.monotonic()
    with pytest.raises(ValueError, match=f"at most {_core.MAX_MTGA_STATES} states, this one has 10201"):
        sparsecoord.train("mtga", game, episodes=1, knowledge="solo_q_learning", solo_episodes=MAX_COUNT,
                          distance="fixed_point")
    assert time.monotonic() - started < 5  # a liveness bound: refused before the endless set-up
