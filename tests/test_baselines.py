"""The reference learners: independent Q-learning never augments; joint-state Q-learning acts
on the joint state of every agent still acting."""

import numpy as np
import pytest

import sparsecoord
from sparsecoord import _core
from sparsecoord.cli import main
from sparsecoord_learners.baselines import JSQ, IQL
from sparsecoord.params import resolve


def raw_run(learner, game, seed=0, episodes=200, eval_episodes=5, **params):
    cfg = learner().core_config(resolve(learner.name, learner.parameters, params), episodes=episodes,
                                eval_episodes=eval_episodes)
    return learner.core_run(game.core, cfg, seed)


@pytest.fixture
def ttg():
    return sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0, max_steps=2000)


@pytest.mark.parametrize("prior", ["value_iteration", "zero"])
def test_iql_never_augments(ttg, prior):
    result = sparsecoord.train("iql", ttg, seed=0, episodes=300, eval_episodes=10, prior=prior)
    assert result.summary["augmented_states"] == [0, 0] and result.summary["augmented_entries"] == [0, 0]


def test_iql_learns_its_local_table_from_the_chosen_prior(ttg):
    prior = raw_run(IQL, ttg, episodes=0)
    for i, q in enumerate(prior["local_q"]):
        np.testing.assert_array_equal(q, _core.value_iteration(ttg._core, i, 0.9))
    scratch = raw_run(IQL, ttg, episodes=0, prior="zero")
    assert all(np.all(q == 0) for q in scratch["local_q"])
    learned = raw_run(IQL, ttg, episodes=100, prior="zero")
    assert all(np.any(q != 0) for q in learned["local_q"])


def test_jsq_covers_the_joint_state_of_two_agents(ttg):
    raw = raw_run(JSQ, ttg, episodes=300)
    assert raw["augmented_entries"] == [len(k) for k in raw["augmented_keys"]]
    for i, keys in enumerate(raw["augmented_keys"]):
        assert np.all(keys[:, 1 + i] == -1) and np.all(keys[:, 2 - i] >= 0)  # the partner is always there
    n = ttg.n_states[0]
    assert n < raw["augmented_entries"][0] <= n * n


def test_jsq_keys_hold_every_partner_still_acting():
    game = sparsecoord.make_game("NJU", rho=0.8, sigma=-10.0, max_steps=2000)
    raw = raw_run(JSQ, game, episodes=150)
    for i, keys in enumerate(raw["augmented_keys"]):
        partners = np.delete(keys[:, 1:], i, axis=1)
        present = (partners >= 0).sum(axis=1)
        assert np.all(present >= 1)
        assert np.any(present == 2)  # both partners present: the full joint state
        assert np.any(present == 1)  # one partner at its goal: the joint state of those still acting


def test_jsq_joint_entries_start_from_the_local_q_by_default(ttg):
    declared = {p.name: p.default for p in JSQ.parameters}
    assert declared["augmented_init"] == "local" and declared["unvisited"] == "local"
    result = sparsecoord.train("jsq", ttg, seed=0, episodes=300, eval_episodes=10)
    assert result.summary["augmented_states"] == result.summary["augmented_entries"]
    zero = sparsecoord.train("jsq", ttg, seed=0, episodes=300, eval_episodes=10, augmented_init="zero")
    assert zero.summary["steps"] != result.summary["steps"]


@pytest.mark.parametrize("name", ["iql", "jsq"])
def test_same_seed_same_numbers(ttg, name):
    a = sparsecoord.train(name, ttg, seed=4, episodes=200, eval_episodes=10)
    b = sparsecoord.train(name, ttg, seed=4, episodes=200, eval_episodes=10)
    assert a.summary["steps"] == b.summary["steps"] and a.summary["reward"] == b.summary["reward"]
    np.testing.assert_array_equal(a.curves["steps"], b.curves["steps"])


@pytest.mark.parametrize("name", ["iql", "jsq"])
def test_bad_parameters_list_the_parameters(ttg, name):
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) tau .*prior"):
        sparsecoord.train(name, ttg, episodes=1, eval_episodes=1, tau=0.2)
    with pytest.raises(ValueError, match="prior must be one of"):
        sparsecoord.train(name, ttg, episodes=1, eval_episodes=1, prior="random")


@pytest.mark.parametrize("name", ["cq", "mtga", "iql", "jsq"])
def test_every_competitor_runs_from_the_command_line(capsys, name):
    assert main(["run", name, "TTG", "--rho", "0.8", "--episodes", "30", "--eval-episodes", "3",
                 "--max-steps", "2000"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"{name} on TTG") and "augmented states" in out


def test_competitors_are_registered_with_counts():
    learners = sparsecoord.registry().learners
    for name in ("cq", "mtga", "iql", "jsq", "ddl", "ddl-ni"):
        assert learners[name].learner.counts
