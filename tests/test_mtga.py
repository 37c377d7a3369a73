"""MTGA: state distances, relative-state-distance similarity, related states, joint
coordination over the related agents, and validation."""

import numpy as np
import pytest

import sparsecoord
from sparsecoord import _core
from sparsecoord.identification import similarities
from sparsecoord_learners.mtga import mtga_config, PARAMETERS
from sparsecoord.params import resolve


def core_config(**params):
    return mtga_config(resolve("mtga", PARAMETERS, params))


def one_step_reference(model, gamma, cost):
    """max_a |R(s,a) - R(t,a)| + gamma K_cost(T(s,a), T(t,a)), straight from the definition."""
    S, A = model.reward.shape
    d = np.zeros((S, S))
    for s in range(S):
        for t in range(S):
            d[s, t] = max(abs(model.reward[s, a] - model.reward[t, a])
                          + gamma * cost(model.transition[s, a], model.transition[t, a]) for a in range(A))
    return d


def total_variation(p, q):
    return 0.5 * np.abs(p - q).sum()


@pytest.mark.parametrize("rho", [1.0, 0.8])
def test_one_step_discrete_distance_is_reward_gap_plus_total_variation(rho):
    game = sparsecoord.make_game("HG", rho=rho)
    for agent in range(2):
        d = _core.mtga_solo_distances(game._core, agent, core_config())
        expected = one_step_reference(game.solo_model(agent), 0.9, total_variation)
        np.testing.assert_allclose(d, expected, atol=1e-12)


def test_one_step_distance_under_the_move_metric_uses_exact_transport():
    game = sparsecoord.make_game("HG", rho=0.8)
    cost = game.distances().astype(float)
    d = _core.mtga_solo_distances(game._core, 0, core_config(metric="shortest_path"))
    expected = one_step_reference(game.solo_model(0), 0.9, lambda p, q: sparsecoord.kantorovich(p, q, cost))
    np.testing.assert_allclose(d, expected, atol=1e-9)


def test_fixed_point_distance_is_the_bisimulation_metric():
    game = sparsecoord.make_game("TTG", rho=0.8)
    model = game.solo_model(1)
    d = _core.mtga_solo_distances(game._core, 1, core_config(distance="fixed_point"))
    reference = sparsecoord.bisimulation_metric(model.transition, model.reward, terminal=model.terminal,
                                                c_r=1.0, c_t=0.9, tol=1e-10)
    np.testing.assert_allclose(d, reference, atol=1e-6)


@pytest.mark.parametrize("params", [{}, {"metric": "bisimulation"}, {"distance": "fixed_point"}])
def test_distances_are_pseudometrics(params):
    game = sparsecoord.make_game("TTG", rho=0.8)
    d = _core.mtga_solo_distances(game._core, 0, core_config(**params))
    assert np.all(d >= 0) and np.all(np.diag(d) == 0)
    np.testing.assert_array_equal(d, d.T)


def test_without_samples_nothing_differs_from_the_solo_model():
    # unsampled (s, a) keep the solo model's values: no evidence of change
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    sim = similarities(game, seed=0, sampling_episodes=0)
    assert np.all(sim["similarity"] == 0) and list(sim["related_states"]) == [0, 0]
    strict = similarities(game, seed=0, min_samples=10**9)
    assert np.all(strict["similarity"] == 0)


def test_related_states_are_those_above_tau_times_the_largest_similarity():
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    sim = similarities(game, seed=3, tau=0.5)
    top = sim["similarity"].max(axis=1)
    np.testing.assert_allclose(sim["threshold"], 0.5 * top)
    np.testing.assert_array_equal(sim["related"], sim["similarity"] > sim["threshold"][:, None])
    assert 0 < sim["related"].sum() < sim["related"].size
    assert not similarities(game, seed=3, tau=1.0)["related"].any()
    everything = similarities(game, seed=3, tau=0.0)
    np.testing.assert_array_equal(everything["related"], everything["similarity"] > 0)
    shared = similarities(game, seed=3, tau=0.5, threshold_scope="global")
    assert shared["threshold"][0] == shared["threshold"][1] == 0.5 * top.max()


def test_the_fixed_point_form_spreads_changes_to_more_states():
    game = sparsecoord.make_game("TTG", rho=1.0, sigma=-10.0)
    one = similarities(game, seed=0, tau=0.5)
    fixed = similarities(game, seed=0, tau=0.5, distance="fixed_point")
    assert fixed["related"].sum() > one["related"].sum() > 0


def test_joint_states_hold_exactly_the_related_agents():
    game = sparsecoord.make_game("NJU", rho=0.8, sigma=-10.0, max_steps=5000)
    cfg = core_config(tau=0.3)
    learning = cfg.learning
    learning.episodes, learning.eval_episodes = 200, 5
    cfg.learning = learning
    raw = _core.run_mtga(game._core, cfg, 0)
    related = np.asarray(raw["related"], dtype=bool)
    assert raw["augmented_entries"] == [len(k) for k in raw["augmented_keys"]]
    assert sum(raw["augmented_entries"]) > 0
    for i, keys in enumerate(raw["augmented_keys"]):
        for own, *partners in keys:
            assert related[i, own] and partners[i] == -1
            present = [(j, s) for j, s in enumerate(partners) if s >= 0]
            assert present and all(related[j, s] for j, s in present)


def test_learner_result_counts_joint_states():
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0, max_steps=2000)
    result = sparsecoord.train("mtga", game, seed=0, episodes=300, eval_episodes=10)
    s = result.summary
    assert s["augmented_states"] == s["augmented_entries"] and sum(s["augmented_states"]) > 0
    assert all(0 < r <= 25 for r in s["related_states"])
    assert set(result.degrees) >= {"state", "degree"} and np.all(result.degrees["partner"] == -1)
    again = sparsecoord.train("mtga", game, seed=0, episodes=300, eval_episodes=10)
    assert again.summary["steps"] == s["steps"] and again.summary["augmented_states"] == s["augmented_states"]


@pytest.mark.parametrize("params, message", [
    ({"distance": "bogus"}, "distance must be one of 'one_step', 'fixed_point'"),
    ({"tua": 0.3}, "unknown parameter.*tau"),
    ({"tau": 1.5}, "tau"),
    ({"min_samples": 0}, "min_samples"),
])
def test_bad_parameters_are_value_errors(params, message):
    with pytest.raises(ValueError, match=message):
        sparsecoord.train("mtga", "TTG", episodes=1, eval_episodes=1, **params)


def test_core_rejects_a_config_without_prior():
    cfg = _core.MtgaConfig()
    cfg.knowledge = _core.IndividualKnowledge.sampling
    with pytest.raises(ValueError, match="prior individual knowledge"):
        _core.identify_mtga(sparsecoord.make_game("TTG")._core, cfg, 0)
