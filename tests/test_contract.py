"""The learner contract (sparsecoord.contract): what a learner's run returns is checked, and
anything but real numbers where numbers are due is refused naming the learner and the field."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import sparsecoord
from sparsecoord.contract import ContractError, checked_table

EPISODES, AGENTS = 3, 2


def table(**changes):
    good = {"length": np.array([5, 6, 7]), "steps": np.full((EPISODES, AGENTS), 5),
            "reward": np.full((EPISODES, AGENTS), 20.0), "collisions": np.zeros((EPISODES, AGENTS), dtype=int),
            "reached": np.ones((EPISODES, AGENTS), dtype=bool)}
    good.update(changes)
    return good


def check(t):
    return checked_table(t, "evaluation", "mine", EPISODES, AGENTS)


def test_a_good_table_passes_and_gains_its_arps():
    out = check(table())
    assert np.allclose(out["arps"], 4.0) and out["steps"].dtype == np.int64


@pytest.mark.parametrize("field, value, words", [
    ("arps", np.full((EPISODES, AGENTS), np.nan), "holds NaN or infinite values"),
    ("arps", np.full((EPISODES, AGENTS), "x"), "must hold real numbers"),
    ("reward", np.full((EPISODES, AGENTS), 1 + 2j), "must hold real numbers"),
    ("steps", np.ones((EPISODES, AGENTS), dtype=bool), "must hold real numbers (not booleans"),
    ("collisions", np.ones((EPISODES, AGENTS), dtype=bool), "must hold real numbers (not booleans"),
    ("bumps", np.full((EPISODES, AGENTS), 0.5), "must hold counts"),
    ("failed_moves", np.zeros((EPISODES + 1, AGENTS)), "must have shape (3, 2)"),
    ("reward", np.full((EPISODES, AGENTS), np.inf), "holds NaN or infinite values"),
])
def test_anything_but_real_numbers_where_numbers_are_due_is_refused(field, value, words):
    with pytest.raises(ContractError, match=rf"learner 'mine': evaluation\['{field}'\] {__import__('re').escape(words)}"):
        check(table(**{field: value}))


@given(st.sampled_from(["steps", "collisions", "reward", "length"]),
       st.sampled_from([np.nan, np.inf, -np.inf, "text", 1j, None]))
def test_no_bad_scalar_slips_through_any_numeric_field(field, bad):
    t = table()
    values = t[field].astype(object)
    values.flat[0] = bad
    t[field] = np.array(values.tolist())
    with pytest.raises(ContractError):
        check(t)


def test_a_learner_returning_a_complex_reward_fails_its_run_naming_it():
    class Complex(sparsecoord.Learner):
        name = "complex"
        parameters = ()

        def run(self, game, *, seed, episodes, eval_episodes, params):
            n = game.n_agents
            rows = {"length": np.ones(eval_episodes, dtype=int), "steps": np.ones((eval_episodes, n), dtype=int),
                    "reward": np.full((eval_episodes, n), 1j), "collisions": np.zeros((eval_episodes, n), dtype=int),
                    "reached": np.zeros((eval_episodes, n), dtype=bool)}
            empty = {k: v[:0] for k, v in rows.items()}
            return sparsecoord.RunResult(self.name, game.name, seed, {}, empty, rows, {})

    with pytest.raises(ContractError, match=r"learner 'complex': curves\['reward'\] must hold real numbers"):
        sparsecoord.train(Complex, "TTG", episodes=0, eval_episodes=2)
