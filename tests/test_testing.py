"""The conformance kit (sparsecoord.testing): every registered game and learner and the
example plugin pass it; broken learners and games are caught with a message naming the
check; the example plugin's README commands and docs/plugins.md's learner run."""

import dataclasses
import importlib.util
import re
import shlex
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from sparsecoord import Learner, Param, Policy, RunResult, make_game, plugins
from sparsecoord.testing import (GAME_CHECKS, LEARNER_CHECKS, ConformanceError, ConformanceWarning, check_game,
                                 check_learner)

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "sparsecoord-example-plugin"
PETTINGZOO = ("pettingzoo-api", "pettingzoo-seeded")
HAVE_PETTINGZOO = importlib.util.find_spec("pettingzoo") is not None
# Small budgets for the test doubles below, which play in a Python loop.
TINY = dict(episodes=4, eval_episodes=2, max_steps=60)


def expected_game_skips():
    return [] if HAVE_PETTINGZOO else list(PETTINGZOO)


def choice_skips(parameters):
    """The learner checks that do not apply without choice or bool parameters, or without
    constraints between parameters."""
    skips = [] if any(p.kind in ("choice", "bool") for p in parameters) else ["choices-refused", "choices-run"]
    return skips + ([] if any(p.constraints for p in parameters) else ["constraints"])


# -- everything registered passes ---------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(plugins.registry().games))
def test_every_registered_game_passes(name):
    report = check_game(name)
    assert report.ok and report.skipped == expected_game_skips()
    assert [r.name for r in report.results] == list(GAME_CHECKS)


@pytest.mark.parametrize("name", sorted(plugins.registry().learners))
def test_every_registered_learner_passes(name):
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConformanceWarning)  # no advice for the built-in ones either
        report = check_learner(name)
    assert report.ok and report.notes == []
    assert report.skipped == choice_skips(plugins.registry().learners[name].learner.parameters)
    assert [r.name for r in report.results] == list(LEARNER_CHECKS)


def test_the_example_plugins_game_and_learner_pass(with_example):
    registry = plugins.registry()
    games = [name for name, e in registry.games.items() if e.source.plugin == "example"]
    learners = [e.name for e in registry.learners.values() if e.source.plugin == "example"]
    assert games == ["CORRIDORS"] and learners == ["py-iql"]
    for game in games:
        assert check_game(game).skipped == expected_game_skips()
    for learner in learners:
        report = check_learner(learner, game=games[0])
        assert report.ok and report.result("cli-bench").status == "passed"


def test_a_layout_file_passes_by_its_path(tmp_path):
    path = tmp_path / "maze.txt"
    path.write_text("name: MAZE\nprovenance: test\nmap:\n1...#\n.#..#\n...#2\nb...a\n")
    report = check_game(path, skip=PETTINGZOO)
    assert report.ok and report.skipped == list(PETTINGZOO)
    assert report.result("layout").detail.startswith("MAZE: 2 agents, 16 cells, a layout file")
    assert "left out on request" in report.result("pettingzoo-api").detail


def test_the_report_reads_as_a_table():
    report = check_game("TTG")
    text = str(report)
    skipped = len(expected_game_skips())
    assert text.splitlines()[0] == f"game 'TTG': {len(GAME_CHECKS) - skipped} passed, {skipped} skipped, 0 failed"
    assert "  passed  goals-reachable: shortest paths [10, 10]" in text
    with pytest.raises(KeyError, match="no check 'nope'"):
        report.result("nope")


# -- the docs' learner, and learners that are not registered ------------------------------------
def docs_learner_namespace():
    """The learner block of docs/plugins.md, executed."""
    text = (ROOT / "docs" / "plugins.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    [block] = [b for b in blocks if "class StickyWalk(Learner)" in b]
    namespace = {"__name__": "docs_plugins_example"}
    exec(compile(block, "docs/plugins.md", "exec"), namespace)
    return namespace


def test_the_docs_learner_passes_and_is_registered_only_for_the_cli_checks(fresh_plugins):
    namespace = docs_learner_namespace()
    learner = namespace["StickyWalk"]
    assert "sticky-walk" not in plugins.registry().learners
    report = check_learner(learner, **TINY)
    assert report.ok and report.notes == [] and report.skipped == choice_skips(learner.parameters)
    assert report.result("cli-bench").status == "passed"
    assert "sticky-walk" not in plugins.registry().learners  # registered for the while only
    assert not any("testing" in f.plugin for f in plugins.registry().failures)


def test_cli_false_leaves_the_command_line_out():
    report = check_learner("iql", cli=False)
    assert report.skipped == ["constraints", "cli-run", "cli-bench"]  # iql declares no constraint
    assert all("left out on request" in report.result(n).detail for n in ("cli-run", "cli-bench"))


# -- broken learners are caught -------------------------------------------------------------------
def walk(game, rng, episodes, reset_seed=None):
    """Episodes of uniformly random actions (for the test doubles): the contract's table."""
    n = game.n_agents
    table = {"length": np.zeros(episodes, dtype=np.int64), "steps": np.zeros((episodes, n), dtype=np.int64),
             "reward": np.zeros((episodes, n)), "collisions": np.zeros((episodes, n), dtype=np.int64),
             "reached": np.zeros((episodes, n), dtype=bool)}
    for episode in range(episodes):
        game.reset(int(rng.integers(2**63)) if reset_seed is None else reset_seed)
        done = truncated = False
        while not (done or truncated):
            acting = ~np.array(game.absorbed)
            result = game.step(rng.integers(4, size=n))
            done, truncated = result.done, result.truncated
            table["length"][episode] += 1
            table["steps"][episode] += acting
            table["reward"][episode] += result.rewards
            table["collisions"][episode] += acting & result.collisions
        table["reached"][episode] = game.absorbed
    return table


class Walker(Learner):
    """Random actions, seeded properly: the base of the broken learners below."""

    name = "test-walker"
    parameters = (Param("alpha", 0.1, "float", "unused", low=0.0, high=1.0),)
    counts = "nothing (always 0)"

    def generator(self, seed):
        return np.random.default_rng(seed)

    def run(self, game, *, seed, episodes, eval_episodes, params):
        rng = self.generator(seed)
        return RunResult(self.name, game.name, seed, dict(params), walk(game, rng, episodes),
                         walk(game, rng, eval_episodes), {"augmented_states": [0] * game.n_agents})


def caught(learner, **options):
    """The ConformanceError check_learner raises on ``learner``."""
    with pytest.raises(ConformanceError) as info:
        check_learner(learner, **{**TINY, "cli": False, **options})
    return info.value


def test_a_sound_walker_passes():
    assert check_learner(Walker, **TINY, cli=False).ok


def test_an_unseeded_generator_is_not_reproducible():
    class Unseeded(Walker):
        """Draws from an unseeded generator."""

        def generator(self, seed):
            return np.random.default_rng()

    error = caught(Unseeded)
    assert error.report.failed == ["reproducible"]
    message = str(error)
    assert message.startswith("learner 'test-walker' on 'TTG': 1 conformance check(s) failed\n"
                              "- reproducible: two runs with seed 0 differ: curves[")
    assert "(first vs second run)" in message and "never from global or unseeded generators" in message
    assert isinstance(error, AssertionError)  # pytest shows it as a plain failure


def test_a_learner_that_ignores_its_seed_is_caught():
    class FixedSeed(Walker):
        """Always seeds with 0, whatever the run's seed."""

        def generator(self, seed):
            return np.random.default_rng(0)

    error = caught(FixedSeed)
    assert error.report.failed == ["seed-matters"]
    assert ("seed-matters: runs with seeds 0 and 1 played exactly the same episodes at rho 0.8: the learner does "
            "not pass its seed on") in str(error)


def test_wrong_shapes_fail_the_contract_and_what_needs_a_result_is_skipped():
    class Transposed(Walker):
        """Returns its tables as (agents, episodes)."""

        def run(self, game, **kwargs):
            result = super().run(game, **kwargs)
            result.curves = {k: (v.T if v.ndim == 2 else v) for k, v in result.curves.items()}
            return result

    error = caught(Transposed, cli=True)
    assert error.report.failed == ["trains", "zero-budget"]
    assert ("- trains: raised ContractError: learner 'test-walker': curves['steps'] must have shape (4, 2) "
            "(episodes, agents), got (2, 4)") in str(error)
    for name in ("summary", "reproducible", "seed-matters", "choices-run", "cli-run", "cli-bench"):
        assert error.report.result(name).detail == "needs trains to pass"
    assert "got (2, 0)" in error.report.result("zero-budget").detail
    assert "test-walker" not in plugins.registry().learners


def test_a_declared_choice_that_does_not_run_is_caught():
    class HalfDone(Walker):
        """Declares a policy it never implemented."""

        parameters = Walker.parameters + (
            Param("policy", "uniform", "choice", "how to walk", choices=("uniform", "sticky")),)

        def run(self, game, *, params, **kwargs):
            if params["policy"] != "uniform":
                raise NotImplementedError(f"policy {params['policy']!r}")
            return super().run(game, params=params, **kwargs)

    error = caught(HalfDone)
    assert error.report.failed == ["choices-run"]
    assert ("- choices-run: policy='sticky' is declared but training with it raised NotImplementedError: "
            "policy 'sticky'") in str(error)
    assert error.report.result("choices-refused").detail == "refused for policy"


def test_nan_in_learner_specific_values_does_not_break_reproducibility():
    class WithNaN(Walker):
        """Reports a statistic that is undefined on this budget."""

        def run(self, game, **kwargs):
            result = super().run(game, **kwargs)
            result.summary["mean_td_error"] = float("nan")
            result.curves["td_error"] = np.full(len(result.curves["length"]), np.nan)
            return result

    report = check_learner(WithNaN, **TINY, cli=False)
    assert report.result("reproducible").status == "passed"


def test_an_invalid_declaration_fails_first_and_alone():
    class Nameless(Walker):
        name = ""

    error = caught(Nameless)
    assert error.report.failed == ["declaration"]
    assert "- declaration: it has no string 'name'" in str(error)
    assert error.report.passed == [] and len(error.report.skipped) == len(LEARNER_CHECKS) - 1


def test_an_unregistered_name_lists_the_registered_learners():
    error = caught("no-such-learner")
    assert "- declaration: unknown learner 'no-such-learner'; registered learners: cq, ddl" in str(error)


def test_parameters_without_bounds_are_advice_not_failures():
    class Unbounded(Walker):
        """Declares a learning rate with no range."""

        parameters = (Param("alpha", 0.1, "float", "learning rate"),)
        counts = ""

    with pytest.warns(ConformanceWarning) as seen:
        report = check_learner(Unbounded, **TINY, cli=False)
    assert report.ok
    assert report.result("parameter-ranges").detail == "1 out-of-range value refused over 1 parameter"  # NaN
    messages = [str(w.message) for w in seen]
    assert "learner 'test-walker' on 'TTG': parameter 'alpha' declares no bounds: any finite number is accepted" \
        in "\n".join(messages)
    assert any("does not say what its augmented_states counts" in m for m in messages)
    assert len([n for n in report.notes if "ran to the step limit" not in n]) == 2  # a random walk of 60 steps


def test_a_learner_that_accepts_out_of_range_values_is_caught(monkeypatch):
    # A framework that forgot a bound (simulated: Param.check lets everything through).
    monkeypatch.setattr(Param, "check", lambda self, value: value)
    error = caught(Walker)
    assert "parameter-ranges" in error.report.failed
    assert "- parameter-ranges: alpha=-5e-324 (just below a number in [0, 1]) was accepted; expected ValueError" \
        in str(error)


def test_skip_takes_check_names_only():
    with pytest.raises(ValueError, match="skip: unknown check.s. 'cli'; checks: declaration, trains"):
        check_learner("iql", skip=("cli",))
    assert check_learner("iql", skip="cli-bench", cli=True).skipped == ["constraints", "cli-bench"]


# -- broken games are caught ----------------------------------------------------------------------
def test_an_unknown_game_names_what_is_registered():
    with pytest.raises(ConformanceError) as info:
        check_game("NO-SUCH-MAP")
    message = str(info.value)
    assert "- layout: 'NO-SUCH-MAP' is neither a registered game (CIT, CMU," in message
    assert info.value.report.failed == ["layout"] and info.value.report.passed == []


def test_a_layout_that_does_not_parse_is_reported_at_its_line(tmp_path):
    path = tmp_path / "walled.txt"
    path.write_text("name: WALLED\nmap:\n1.#.a\n2.#.b\n")
    with pytest.raises(ConformanceError) as info:
        check_game(path)
    assert info.value.report.failed == ["layout"]
    assert f"- layout: raised ValueError: {path}:" in str(info.value)
    assert "unreachable" in str(info.value)


def test_a_game_whose_seed_does_not_reach_the_draws_is_caught(monkeypatch):
    from sparsecoord.game import Game

    rollouts = Game.random_rollouts
    monkeypatch.setattr(Game, "random_rollouts", lambda self, episodes, seed: rollouts(self, episodes, 0))
    with pytest.raises(ConformanceError) as info:
        check_game("TTG", skip=PETTINGZOO)
    assert info.value.report.failed == ["seed-sensitive"]
    assert "for each of the seeds [0, 1, 2, 3]: the seed does not reach the game's random draws" in str(info.value)


def test_without_pettingzoo_its_checks_are_skipped_loudly(monkeypatch):
    monkeypatch.setitem(sys.modules, "pettingzoo", None)  # import pettingzoo raises ImportError
    with pytest.warns(ConformanceWarning) as seen:
        report = check_game("TTG")
    assert report.ok and report.skipped == list(PETTINGZOO)
    assert [str(w.message).split(": pettingzoo is not installed")[0] for w in seen] == [
        f"game 'TTG': check {name} skipped" for name in PETTINGZOO]
    assert "pip install 'sparsecoord[pettingzoo]'" in report.result("pettingzoo-seeded").detail
    with pytest.raises(ConformanceError, match="require_pettingzoo=True"):
        check_game("TTG", require_pettingzoo=True)


# -- the example plugin's README commands ------------------------------------------------------------
def readme_commands():
    text = (EXAMPLE / "README.md").read_text(encoding="utf-8")
    lines = []
    for block in re.findall(r"```bash\n(.*?)```", text, flags=re.S):
        lines += [line.split(" #")[0].strip() for line in block.splitlines() if line.strip()]
    return lines


def with_options(command):
    """A command with ``[optional parts]``: without them, then with them."""
    if "[" not in command:
        return [command]
    return [re.sub(r"\s*\[[^]]*\]", "", command), re.sub(r"\[([^]]*)\]", r"\1", command)]


def run_test_file(path):
    """Runs every test function of a pytest file (what ``pytest PATH`` would), in this process."""
    spec = importlib.util.spec_from_file_location(f"example_tests_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    tests = [getattr(module, name) for name in dir(module) if name.startswith("test_")]
    for test in tests:
        test()
    return len(tests)


def test_the_example_readme_commands_run(with_example, capsys):
    from sparsecoord.cli import main

    commands = readme_commands()
    assert commands and any(c.startswith("pytest ") for c in commands)
    for command in commands:
        argv = shlex.split(command)
        if argv[:2] == ["pip", "install"]:  # installed by the installed_example fixture, or pytest itself
            assert [ROOT / a if a.startswith(".") else a for a in argv[2:]] in ([EXAMPLE], ["pytest"]), command
        elif argv[0] == "sparsecoord":
            for variant in with_options(command):
                assert main(shlex.split(variant)[1:]) == 0, variant
                assert capsys.readouterr().out.strip(), variant
        elif argv[0] == "pytest":
            [folder] = argv[1:]
            files = sorted((ROOT / folder).glob("test_*.py"))
            assert files and sum(run_test_file(f) for f in files) >= 2
        else:
            pytest.fail(f"a command of the example's README that no test runs: {command}")


def test_the_readme_options_are_expanded():
    assert with_options("sparsecoord run x --episodes 2 [--set envs=64]") == [
        "sparsecoord run x --episodes 2", "sparsecoord run x --episodes 2 --set envs=64"]


# -- a kept policy, and evaluations that run to the step limit ------------------------------------
def pushing(game, episodes):
    """Episodes of every agent pushing up (against a wall sooner or later): the contract's table."""
    n = game.n_agents
    table = {"length": np.zeros(episodes, dtype=np.int64), "steps": np.zeros((episodes, n), dtype=np.int64),
             "reward": np.zeros((episodes, n)), "collisions": np.zeros((episodes, n), dtype=np.int64),
             "reached": np.zeros((episodes, n), dtype=bool)}
    for episode in range(episodes):
        game.reset(episode)
        truncated = False
        while not truncated:
            acting = ~np.array(game.absorbed)
            result = game.step(np.zeros(n, dtype=np.int64))
            truncated = result.truncated
            table["length"][episode] += 1
            table["steps"][episode] += acting
            table["reward"][episode] += result.rewards
        table["reached"][episode] = game.absorbed
    return table


def pushing_policy(game, seed, name="test-walker"):
    q = np.zeros((game.n_agents, game.n_states[0], 4))
    q[:, :, 0] = 1.0  # up, with no tie
    return Policy.from_q_tables(game, q, learner=name, evaluation_seed=seed)


class PythonPusher(Walker):
    """Learns at random, then pushes up in a Python loop: every evaluation episode runs to the limit."""

    def run(self, game, *, seed, episodes, eval_episodes, params):
        result = super().run(game, seed=seed, episodes=episodes, eval_episodes=0, params=params)
        result.evaluation = pushing(game, eval_episodes)
        return result


class CorePusher(Walker):
    """The same greedy policy, evaluated in the core through the policy it keeps."""

    def run(self, game, *, seed, episodes, eval_episodes, params):
        result = super().run(game, seed=seed, episodes=episodes, eval_episodes=0, params=params)
        result.policy = pushing_policy(game, seed)
        result.evaluation = result.policy.evaluate(game, episodes=eval_episodes)
        return result


def test_a_learner_without_a_policy_has_the_policy_check_skipped():
    report = check_learner(Walker, **{**TINY, "max_steps": 2000}, cli=False)
    assert report.result("policy").status == "skipped"
    assert "keeps no policy (RunResult.policy is None), so sparsecoord replay refuses it" in \
        report.result("policy").detail


def test_a_python_evaluation_that_always_runs_to_the_step_limit_is_advised():
    with pytest.warns(ConformanceWarning, match="every one of the 2 evaluation episodes ran to the step limit") as seen:
        report = check_learner(PythonPusher, **TINY, cli=False)
    assert report.ok
    [note] = report.notes
    assert "Policy.from_q_tables(game, local_q)" in note and "policy.evaluate(game, episodes=eval_episodes)" in note
    assert any("cycle detection" in str(w.message) for w in seen)


def test_a_learner_evaluating_through_its_kept_policy_passes_without_advice():
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConformanceWarning)
        report = check_learner(CorePusher, **TINY, cli=False)
    assert report.ok and report.notes == []
    assert report.result("policy").detail == ("a none policy that replays the run's 2 evaluation episodes, saved and "
                                              "loaded too")
    assert (report.result("trains").status, report.result("summary").status) == ("passed", "passed")


def test_a_kept_policy_that_does_not_replay_the_evaluation_is_caught():
    class Mismatched(Walker):
        """Keeps a policy but evaluates otherwise."""

        def run(self, game, *, seed, episodes, eval_episodes, params):
            result = super().run(game, seed=seed, episodes=episodes, eval_episodes=eval_episodes, params=params)
            result.policy = pushing_policy(game, seed)  # kept, but the evaluation was a random walk
            return result

    error = caught(Mismatched, max_steps=2000)
    assert error.report.failed == ["policy"]
    assert "- policy: the kept policy, played from its evaluation_seed, does not replay the run's evaluation: " \
           "evaluation['length'][0] is 2000 vs " in str(error)
    assert "evaluation = policy.evaluate(game, episodes=eval_episodes)" in str(error)


@pytest.mark.parametrize("policy, message", [
    ("a policy", "RunResult.policy must be a sparsecoord.Policy (Policy.from_q_tables), got str"),
    ("another game", "the policy names game 'CMU', the run 'TTG'"),
    ("another map", "the kept policy does not play on the run's game: policy of test-walker on TTG"),
])
def test_a_kept_policy_that_is_no_policy_of_the_run_is_caught(policy, message):
    class Broken(CorePusher):
        """Keeps something else than its own policy."""

        def run(self, game, **kwargs):
            result = super().run(game, **kwargs)
            cmu = make_game("CMU")
            result.policy = {"a policy": "a policy", "another game": dataclasses.replace(result.policy, game="CMU"),
                             "another map": pushing_policy(cmu, 0)}[policy]
            if policy == "another map":
                result.policy.game = game.name
            return result

    error = caught(Broken)
    assert error.report.failed == ["policy"] and message in str(error)


def test_a_policy_naming_another_learner_is_advice():
    class Anonymous(CorePusher):
        """Keeps a policy without its name."""

        def run(self, game, **kwargs):
            result = super().run(game, **kwargs)
            result.policy = dataclasses.replace(result.policy, learner="python")
            return result

    with pytest.warns(ConformanceWarning, match="the kept policy names learner 'python', not 'test-walker'"):
        assert check_learner(Anonymous, **TINY, cli=False).ok
