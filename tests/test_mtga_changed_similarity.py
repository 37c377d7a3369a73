"""MTGA's one-step similarity computed over the pairs with a changed state only: the same
numbers, bit for bit, as the definition on the two full S x S tables of state distances,
and no S x S table (so no bound on the states but the sampling one)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sparsecoord
from sparsecoord import _core
from sparsecoord.identification import similarities
from sparsecoord.params import resolve
from sparsecoord_learners.mtga import PARAMETERS, mtga_config


def core_config(preset="default", **params):
    return mtga_config(resolve("mtga", PARAMETERS, params, preset))


@settings(max_examples=40, deadline=None)
@given(game=st.sampled_from(["TTG", "HG", "TR", "CMU", "ISR", "CIT", "NJU", "NTU"]),
       rho=st.sampled_from([1.0, 0.8, 0.5]), sigma=st.sampled_from([0.0, -10.0]),
       seed=st.integers(0, 2**64 - 1), metric=st.sampled_from(["discrete", "shortest_path", "bisimulation"]),
       min_samples=st.integers(1, 5), sampling_episodes=st.sampled_from([0, 5, 50, 500]),
       preset=st.sampled_from(["default", "paper"]))
def test_similarities_equal_the_full_tables_bit_for_bit(game, rho, sigma, seed, metric, min_samples,
                                                        sampling_episodes, preset):
    g = sparsecoord.make_game(game, rho=rho, sigma=sigma)
    cfg = core_config(preset, metric=metric, min_samples=min_samples, sampling_episodes=sampling_episodes)
    fast = _core.identify_mtga(g._core, cfg, seed)
    np.testing.assert_array_equal(fast["similarity"], _core.mtga_dense_similarity(g._core, cfg, seed))


def test_a_larger_map_agrees_with_the_full_tables():
    game = sparsecoord.make_game("rooms-30x30-a4-s0", rho=0.8)
    cfg = core_config()
    fast = _core.identify_mtga(game._core, cfg, 11)
    assert 0 < min(fast["changed_states"]) and max(fast["changed_states"]) < 808  # a shortcut was taken
    np.testing.assert_array_equal(fast["similarity"], _core.mtga_dense_similarity(game._core, cfg, 11))


def test_the_fixed_point_keeps_the_full_tables():
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    cfg = core_config(distance="fixed_point")
    np.testing.assert_array_equal(_core.identify_mtga(game._core, cfg, 2)["similarity"],
                                  _core.mtga_dense_similarity(game._core, cfg, 2))


def test_changed_states_are_those_the_samples_reached():
    game = sparsecoord.make_game("CMU", rho=0.8, sigma=-10.0)
    sim = similarities(game, seed=4)
    assert np.all(sim["changed_states"] > 0) and np.all(sim["changed_states"] < game.n_states[0])
    assert np.all(similarities(game, seed=4, sampling_episodes=0)["changed_states"] == 0)
    assert np.all(similarities(game, seed=4, min_samples=10**9)["changed_states"] == 0)
    # rarer evidence enters fewer rows of the empirical model
    assert np.all(similarities(game, seed=4, min_samples=20)["changed_states"] <= sim["changed_states"])


def test_a_state_far_from_every_change_is_still_measured_against_the_changed_ones():
    # sim(u) of an unchanged u is ||d'(u, .) - d^(u, .)|| over the changed states: not zero
    game = sparsecoord.make_game("CMU", rho=0.8, sigma=-10.0)
    cfg = core_config()
    raw = _core.identify_mtga(game._core, cfg, 4)
    assert np.count_nonzero(raw["similarity"][0]) > raw["changed_states"][0]


def test_one_step_serves_maps_beyond_the_fixed_point_bound():
    side = 101  # 10,201 free cells: more than _core.MAX_MTGA_STATES
    rows = ["." * side for _ in range(side)]
    rows[0], rows[-1] = "1" + "." * (side - 2) + "a", "2" + "." * (side - 2) + "b"
    game = sparsecoord.make_game(sparsecoord.parse_layout("map:\n" + "\n".join(rows) + "\n", "open.txt"), rho=0.8)
    assert game.n_states[0] > _core.MAX_MTGA_STATES
    sim = similarities(game, seed=0, sampling_episodes=2)
    assert sim["similarity"].shape == (2, side * side)
    assert np.all(sim["changed_states"] > 0) and np.all(sim["related_states"] > 0)
    with pytest.raises(ValueError, match="distance='one_step', which keeps no S x S table"):
        similarities(game, seed=0, sampling_episodes=2, distance="fixed_point")
