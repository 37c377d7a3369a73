"""Constraints between a learner's parameters (params.Constraint), checked declarations
(learner names, choices=) and the unknown-parameter message, as a plugin author and a user
of the command line meet them."""

import json

import numpy as np
import pytest

import sparsecoord
from sparsecoord import Learner, Param, RunResult, hookimpl, plugins
from sparsecoord.cli import MAX_MESSAGE, main, one_line
from sparsecoord.params import Constraint, declaration_problem, learner_name_problem, resolve
from sparsecoord.results import episode_table, evaluation_summary
from sparsecoord.testing import ConformanceError, check_learner

BETA_LE_ALPHA = Constraint("beta <= alpha", lambda p: p["beta"] <= p["alpha"], "beta must not exceed alpha")


def declared(constraint=BETA_LE_ALPHA, **alpha):
    return (Param("alpha", 0.1, "float", "learning rate", low=0.0, high=1.0, **alpha),
            Param("beta", 0.05, "float", "slower rate", low=0.0, high=1.0, constraints=(constraint,)))


class Constrained(Learner):
    """A learner whose two rates are related (for the tests)."""

    name = "constrained"
    counts = "nothing (always 0)"
    parameters = declared()

    def run(self, game, *, seed, episodes, eval_episodes, params):
        rng = np.random.default_rng(seed)

        def table(n):
            rows = {k: np.zeros((n, game.n_agents)) for k in ("steps", "reward", "collisions", "reached")}
            rows["reward"] = rng.random((n, game.n_agents))
            return episode_table({"length": np.ones(n, dtype=np.int64), **rows})

        evaluation = table(eval_episodes)
        summary = {**evaluation_summary(evaluation), "augmented_states": [0] * game.n_agents}
        return RunResult(self.name, game.name, seed, dict(params), table(episodes), evaluation, summary)


@pytest.fixture
def registered(fresh_plugins):
    class Plugin:
        @hookimpl
        def register_learners(self, register):
            register(Constrained)

    name = sparsecoord.register_plugin(Plugin(), name="constrained-plugin")
    yield
    sparsecoord.unregister_plugin(name)


# -- resolve and train ----------------------------------------------------------------------------
def test_the_defaults_resolve_and_a_violation_names_the_constraint_and_the_values():
    assert resolve("x", declared(), {}) == {"alpha": 0.1, "beta": 0.05}
    assert resolve("x", declared(), {"alpha": 0.5, "beta": 0.5}) == {"alpha": 0.5, "beta": 0.5}
    with pytest.raises(ValueError) as info:
        resolve("x", declared(), {"beta": 0.5})
    assert str(info.value) == ("learner 'x': beta must not exceed alpha (constraint beta <= alpha; got beta=0.5, "
                               "alpha=0.1 (the default))")
    with pytest.raises(ValueError, match=r"got beta=0.3, alpha=0.2\)$"):
        resolve("x", declared(), {"alpha": 0.2, "beta": 0.3}, preset="paper")


def test_train_refuses_values_that_break_a_constraint():
    with pytest.raises(ValueError, match=r"learner 'constrained': beta must not exceed alpha \(constraint beta <= "
                                         r"alpha; got beta=0.9, alpha=0.1 \(the default\)\)"):
        sparsecoord.train(Constrained, "TTG", episodes=1, eval_episodes=1, beta=0.9)
    result = sparsecoord.train(Constrained, "TTG", episodes=2, eval_episodes=1, alpha=0.9, beta=0.9)
    assert result.params == {"alpha": 0.9, "beta": 0.9}


def test_run_set_that_breaks_a_constraint_is_one_line_exit_2(registered, capsys):
    assert main(["run", "constrained", "TTG", "--episodes", "2", "--eval-episodes", "1", "--set", "beta=0.5"]) == 2
    err = capsys.readouterr().err
    assert err == ("sparsecoord: error: learner 'constrained': beta must not exceed alpha (constraint beta <= alpha; "
                   "got beta=0.5, alpha=0.1 (the default))\n")
    assert main(["run", "constrained", "TTG", "--episodes", "2", "--eval-episodes", "1",
                 "--set", "beta=0.5", "--set", "alpha=0.5"]) == 0
    assert "constrained on TTG (seed 0)" in capsys.readouterr().out


def test_params_prints_the_constraints(registered, capsys):
    assert main(["params", "constrained"]) == 0
    out = capsys.readouterr().out
    assert "1 constraint between parameters (checked once every value is set):\n" \
           "  beta <= alpha: beta must not exceed alpha\n" in out
    assert main(["params", "constrained", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["constraints"] == [{"text": "beta <= alpha", "message": "beta must not exceed alpha",
                                       "parameter": "beta", "names": ["beta", "alpha"]}]
    assert main(["params", "iql", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["constraints"] == []


# -- declarations ---------------------------------------------------------------------------------
@pytest.mark.parametrize("constraint, words", [
    (Constraint("betta <= alfa", lambda p: True, "typo"), "names no declared parameter"),
    (Constraint("beta > alpha", lambda p: p["beta"] > p["alpha"], "beta must exceed alpha"),
     "beta must exceed alpha (constraint beta > alpha; got beta=0.05 (the default), alpha=0.1 (the default)) "
     "(the values of the default preset must satisfy every constraint)"),
    (Constraint("beta <= alpha", lambda p: p["betta"] <= p["alpha"], "m"), "its check raised KeyError: 'betta'"),
])
def test_a_bad_constraint_is_a_declaration_problem(constraint, words):
    problem = declaration_problem("x", declared(constraint))
    assert words in problem


def test_a_constraint_is_text_a_callable_and_a_message():
    with pytest.raises(ValueError, match="message must be a non-empty line of text"):
        Constraint("beta <= alpha", lambda p: True, "")
    with pytest.raises(TypeError, match="check must be callable"):
        Constraint("beta <= alpha", "beta <= alpha", "m")
    with pytest.raises(ValueError, match="constraints must be a tuple of sparsecoord.Constraint"):
        Param("beta", 0.1, "float", "b", constraints=("beta <= alpha",))
    assert Param("beta", 0.1, "float", "b", constraints=[BETA_LE_ALPHA]).constraints == (BETA_LE_ALPHA,)


@pytest.mark.parametrize("kind, default", [("int", 1), ("float", 0.5), ("bool", True)])
def test_choices_are_refused_where_they_make_no_sense(kind, default):
    with pytest.raises(ValueError, match=f"parameter 'p': choices= is only for kind 'choice', not '{kind}'"):
        Param("p", default, kind, "doc", choices=("a", "b"))


@pytest.mark.parametrize("name", ["my learner", " ddl", "a/b", "q@paper", "-x", "é"])
def test_a_learner_name_the_command_line_cannot_take_is_refused_at_registration(name, fresh_plugins):
    assert "no spaces" in learner_name_problem(name)
    bad = type("Bad", (Constrained,), {"name": name})
    assert "no spaces" in plugins.learner_problem(bad)

    class Plugin:
        @hookimpl
        def register_learners(self, register):
            register(bad)

    registered = sparsecoord.register_plugin(Plugin(), name="bad-name")
    try:
        reg = plugins.registry()
        assert name.lower() not in reg.learners
        assert any("must be letters, digits" in f.error for f in reg.failures)
    finally:
        sparsecoord.unregister_plugin(registered)


@pytest.mark.parametrize("name", ["ddl", "ddl-ni", "py-iql", "my_learner2", "x.y", "q+"])
def test_names_the_command_line_takes_are_fine(name):
    assert learner_name_problem(name) == ""


# -- the unknown-parameter message ----------------------------------------------------------------
def test_an_unknown_parameter_names_the_closest_and_the_command_that_describes_them():
    with pytest.raises(ValueError) as info:
        sparsecoord.train("ddl", "TTG", taux=0.3)
    message = str(info.value)
    assert message.startswith("unknown parameter(s) taux for learner 'ddl' (did you mean tau? sparsecoord params ddl "
                              "describes them); its parameters: knowledge (one of")
    assert "tau (a number in [0, 1])" in message  # the whole listing, in Python


def test_the_command_line_cuts_the_listing_between_items(capsys):
    assert main(["run", "ddl", "TTG", "--set", "taux=1"]) == 2
    line = capsys.readouterr().err.rstrip("\n")
    message = line[len("sparsecoord: error: "):]
    assert len(message) <= MAX_MESSAGE and "\n" not in message
    assert "did you mean tau? sparsecoord params ddl describes them" in message
    assert message.endswith("]), ...")  # after a whole item, never mid-word


@pytest.mark.parametrize("text, expected", [
    ("short", "short"),
    ("word " * 100, ("word " * 59).rstrip() + " ..."),
    ("x" * 400, "x" * 297 + "..."),
    ("a, " + ", ".join(["item"] * 100), None),
])
def test_one_line_cuts_at_a_boundary(text, expected):
    cut = one_line(text)
    assert len(cut) <= MAX_MESSAGE
    if expected is not None:
        assert cut == expected
    else:
        assert cut.endswith("item, ...")


# -- the conformance kit --------------------------------------------------------------------------
TINY = dict(episodes=2, eval_episodes=1, cli=False)


def test_the_kit_checks_the_presets_and_a_refused_violation():
    report = check_learner(Constrained, **TINY)
    result = report.result("constraints")
    assert result.status == "passed"
    assert result.detail == "both presets satisfy 1 constraint; refused: beta <= alpha (beta=1.0)"


def test_the_kit_catches_a_check_that_fails_on_an_allowed_value():
    class NoneAllowed(Constrained):
        """alpha may be None, but the check compares it."""

        name = "none-allowed"
        parameters = declared(none="no learning rate")

    with pytest.raises(ConformanceError) as info:
        check_learner(NoneAllowed, **TINY)
    assert info.value.report.failed == ["constraints"]
    assert "constraint 'beta <= alpha' raised TypeError" in str(info.value)
    assert "{'alpha': None}" in str(info.value)
