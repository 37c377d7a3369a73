"""Learner and game parameters under fuzzing: every value either works or is refused with a
ValueError/TypeError that names the parameter; nothing crashes, narrows or hangs."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sparsecoord
from sparsecoord.budget import EntryLimitExceeded
from sparsecoord.game import GAME_OPTIONS
from sparsecoord.limits import MAX_COUNT
from sparsecoord.params import Param
from sparsecoord.plugins import registry

TINY_MAP = "name: tiny\nmap:\n1.a\n2.b\n"
LEARNERS = sorted(registry().learners)
BUILT_IN = [name for name in LEARNERS if registry().learners[name].source.plugin == "learners"]


def hostile_values():
    """Values a user or a script might pass by mistake, plus small valid ones. Large valid
    counts are left out: they are valid, and a run with them takes as long as they say."""
    return st.one_of(
        st.integers(-3, 30),
        st.sampled_from([-(2**63), 2**31, 2**32 + 1, 2**40, 2**63, 2**64, MAX_COUNT + 1]),
        st.floats(allow_nan=True, allow_infinity=True),
        st.sampled_from([0.5, 1e-300, -0.0, 1.0]),
        st.booleans(),
        st.text(max_size=8),
        st.none(),
        st.lists(st.integers(0, 3), max_size=2),
    )


@pytest.fixture(scope="module")
def tiny_game():
    return sparsecoord.make_game(sparsecoord.parse_layout(TINY_MAP, "tiny.txt"), max_steps=30)


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(learner=st.sampled_from(BUILT_IN), data=st.data())
def test_any_value_of_any_parameter_runs_or_is_refused_naming_it(tiny_game, learner, data):
    declared = {p.name: p for p in registry().learners[learner].learner.parameters}
    name = data.draw(st.sampled_from(sorted(declared)), label="parameter")
    value = data.draw(hostile_values(), label="value")
    try:
        result = sparsecoord.train(learner, tiny_game, seed=0, episodes=3, eval_episodes=1, **{name: value})
    except (ValueError, TypeError) as exc:
        assert name in str(exc), str(exc)
        return
    except EntryLimitExceeded as exc:  # a valid bound the run needs more than: it says which
        assert name in ("max_entries", "max_groups") and name in str(exc), str(exc)
        return
    assert result.params[name] == declared[name].check(value)


@settings(max_examples=200, deadline=None)
@given(option=st.sampled_from([option.name for option in GAME_OPTIONS]), value=hostile_values())
def test_any_value_of_any_game_option_builds_a_game_or_is_refused_naming_it(option, value):
    try:
        game = sparsecoord.make_game("TTG", **{option: value})
    except (ValueError, TypeError) as exc:
        assert option in str(exc), str(exc)
        return
    shown = game.options.get(option, value)
    if option == "goal_reward" and value is None:
        return
    assert shown == value or (isinstance(value, float) and math.isclose(shown, value))


@settings(max_examples=200, deadline=None)
@given(seed=hostile_values(), episodes=hostile_values())
def test_seeds_and_episode_counts_are_checked_against_the_core_range(seed, episodes):
    game = sparsecoord.make_game("TTG", max_steps=20)
    try:
        game.random_rollouts(episodes, seed)
    except (ValueError, TypeError) as exc:
        assert "seed" in str(exc) or "episodes" in str(exc), str(exc)


def test_int_parameters_without_a_bound_get_the_documented_one():
    assert Param("n", 1, "int", "a count", low=0).high == MAX_COUNT
    assert Param("n", 1, "int", "a count", low=0).allowed() == "an integer in [0, 1000000000]"
    with pytest.raises(ValueError, match=r"n must be an integer in \[0, 1000000000\], got 1099511627776"):
        Param("n", 1, "int", "a count", low=0).check(2**40)


def test_numpy_booleans_are_booleans_for_a_parameter_as_for_a_game_option():
    flag = Param("flag", True, "bool", "a switch")
    assert flag.check(np.bool_(False)) is False
    assert sparsecoord.make_game("TTG", swap_collisions=np.bool_(False)).options["swap_collisions"] is False


@pytest.mark.parametrize("text, value", [("true", True), ("Yes", True), ("on", True), ("1", True),
                                         ("false", False), ("NO", False), ("off", False), ("0", False)])
def test_one_boolean_parser_serves_learner_parameters_and_game_options(text, value):
    from sparsecoord.game import parse_game_options
    from sparsecoord.params import parse_assignments

    declared = registry().learners["ddl"].learner.parameters
    assert parse_assignments("ddl", declared, [f"coordinate_collisions={text}"]) == {"coordinate_collisions": value}
    assert parse_game_options([f"standing_collisions={text}"]) == {"standing_collisions": value}


def test_a_word_that_is_not_a_boolean_names_the_words_allowed():
    from sparsecoord.game import parse_game_options

    with pytest.raises(ValueError, match=r"game option swap_collisions must be true or false \(true/yes/on/1 or"):
        parse_game_options(["swap_collisions=maybe"])
