"""Ground metrics: the discrete metric, the Ferns et al. bisimulation metric and the move distances
as identification searches them."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sparsecoord

TOL = 1e-10


def test_discrete_metric():
    d = sparsecoord.discrete_metric(4)
    assert d.shape == (4, 4) and d.dtype == np.float64
    assert (np.diag(d) == 0).all() and (d + np.eye(4) == 1).all()
    assert sparsecoord.discrete_metric(0).shape == (0, 0)
    with pytest.raises(ValueError, match="n must be >= 0"):
        sparsecoord.discrete_metric(-1)


# ---- random MDPs: metric axioms and the fixed point -----------------------------------------


@st.composite
def random_mdp(draw):
    n_states = draw(st.integers(1, 6))
    n_actions = draw(st.integers(1, 3))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    transition = rng.random((n_states, n_actions, n_states))
    transition *= rng.random(transition.shape) < 0.5  # sparse rows, as in grid worlds
    transition[..., 0] += 1e-3 * (transition.sum(axis=2) == 0)
    transition /= transition.sum(axis=2, keepdims=True)
    reward = rng.integers(-1, 2, (n_states, n_actions)).astype(float)  # ties make zeros likely
    return transition, reward


def bellman_update(d, transition, reward, c_r, c_t):
    """One application of the Ferns operator, computed with the public single-pair API."""
    n_states, n_actions = reward.shape
    out = np.zeros_like(d)
    for s, t in itertools.combinations(range(n_states), 2):
        out[s, t] = out[t, s] = max(
            c_r * abs(reward[s, a] - reward[t, a]) + c_t * sparsecoord.kantorovich(transition[s, a], transition[t, a], d)
            for a in range(n_actions)
        )
    return out


@settings(max_examples=40, deadline=None)
@given(random_mdp())
def test_bisimulation_metric_is_a_pseudometric_fixed_point(mdp):
    transition, reward = mdp
    d = sparsecoord.bisimulation_metric(transition, reward, tol=TOL)
    n = len(reward)
    assert d.shape == (n, n)
    assert (np.diag(d) == 0).all()
    assert (d == d.T).all()
    assert (d >= 0).all()
    for s, t, u in itertools.product(range(n), repeat=3):
        assert d[s, u] <= d[s, t] + d[t, u] + 1e-9
    # within tol * c_t / (1 - c_t) of the fixed point, so one more step moves it very little
    np.testing.assert_allclose(bellman_update(d, transition, reward, 1.0, 0.9), d, rtol=0, atol=10 * TOL)


def test_reward_only_metric_when_c_t_is_zero():
    rng = np.random.default_rng(5)
    transition = rng.random((4, 2, 4))
    transition /= transition.sum(axis=2, keepdims=True)
    reward = rng.random((4, 2))
    d = sparsecoord.bisimulation_metric(transition, reward, c_r=2.0, c_t=0.0)
    expected = 2.0 * np.abs(reward[:, None, :] - reward[None, :, :]).max(axis=2)
    np.testing.assert_allclose(d, expected, rtol=1e-15)


def test_two_self_loops_have_the_closed_form_distance():
    """d = c_r |r_a - r_b| + c_t d  =>  d = c_r |r_a - r_b| / (1 - c_t)."""
    transition = np.array([[[1.0, 0.0]], [[0.0, 1.0]]])
    reward = np.array([[1.0], [0.25]])
    d = sparsecoord.bisimulation_metric(transition, reward, c_r=1.0, c_t=0.5, tol=1e-13)
    assert math.isclose(d[0, 1], 0.75 / 0.5, rel_tol=1e-11)


# ---- bisimilar states in a handmade MDP ---------------------------------------------------------


def handmade_mdp():
    """One action except where noted; states:
    0, 1: absorbing goals (terminal), rewards would differ but terminal states earn 0;
    2 -> 0 and 3 -> 1 with reward 1 each: bisimilar (their targets are);
    4 -> 0 with reward 0.5: not bisimilar to 2;
    5 -> 0 or 1 with probability 1/2 and reward 1: bisimilar to 2 (0 and 1 are bisimilar);
    6 -> 2 or 4 with probability 1/2, reward 0;  7 -> 3 or 4 likewise: bisimilar;
    8 -> 8 forever with reward 1: not bisimilar to anything else.
    """
    n = 9
    transition = np.zeros((n, 2, n))
    reward = np.zeros((n, 2))

    def move(s, targets, r):
        for a in range(2):
            for t, prob in targets.items():
                transition[s, a, t] = prob
            reward[s, a] = r

    move(0, {0: 1.0}, 5.0)  # overridden: terminal
    move(1, {2: 1.0}, -3.0)  # overridden: terminal
    move(2, {0: 1.0}, 1.0)
    move(3, {1: 1.0}, 1.0)
    move(4, {0: 1.0}, 0.5)
    move(5, {0: 0.5, 1: 0.5}, 1.0)
    move(6, {2: 0.5, 4: 0.5}, 0.0)
    move(7, {3: 0.5, 4: 0.5}, 0.0)
    move(8, {8: 1.0}, 1.0)
    terminal = np.zeros(n, dtype=bool)
    terminal[[0, 1]] = True
    return transition, reward, terminal


def test_zero_exactly_between_bisimilar_states_and_positive_otherwise():
    transition, reward, terminal = handmade_mdp()
    d = sparsecoord.bisimulation_metric(transition, reward, terminal=terminal)
    classes = [{0, 1}, {2, 3, 5}, {4}, {6, 7}, {8}]
    for s, t in itertools.combinations(range(len(reward)), 2):
        bisimilar = any(s in c and t in c for c in classes)
        if bisimilar:
            assert d[s, t] == 0.0, (s, t)
        else:
            assert d[s, t] > 0.1, (s, t)
    assert math.isclose(d[2, 4], 0.5, rel_tol=1e-12)  # reward gap, same target
    assert d[0, 8] > 1.0  # an endless reward of 1 against nothing


def test_terminal_flags_override_the_rows():
    transition, reward, terminal = handmade_mdp()
    with_flags = sparsecoord.bisimulation_metric(transition, reward, terminal=terminal)
    rows = transition.copy()
    rows[0, :, :], rows[1, :, :] = 0.0, 0.0
    rows[0, :, 0], rows[1, :, 1] = 1.0, 1.0
    zeroed = reward.copy()
    zeroed[[0, 1]] = 0.0
    np.testing.assert_array_equal(sparsecoord.bisimulation_metric(rows, zeroed), with_flags)


# ---- validation ---------------------------------------------------------------------------------


def simple_mdp():
    transition = np.zeros((2, 1, 2))
    transition[0, 0, 1] = transition[1, 0, 0] = 1.0
    return transition, np.array([[0.0], [1.0]])


def test_bisimulation_validation():
    transition, reward = simple_mdp()
    bad = transition.copy()
    bad[0, 0, 1] = 0.9
    with pytest.raises(ValueError, match=r"transition\[0, 0, :\] sums to 0\.9"):
        sparsecoord.bisimulation_metric(bad, reward)
    bad[0, 0, 0], bad[0, 0, 1] = -0.1, 1.1
    with pytest.raises(ValueError, match=r"transition\[0, 0, 0\] = -0\.1"):
        sparsecoord.bisimulation_metric(bad, reward)
    with pytest.raises(ValueError, match=r"reward\[1, 0\] = nan"):
        sparsecoord.bisimulation_metric(transition, np.array([[0.0], [np.nan]]))
    with pytest.raises(ValueError, match=r"reward must have shape \(S, A\) = \(2, 1\)"):
        sparsecoord.bisimulation_metric(transition, np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"transition must have shape \(S, A, S\)"):
        sparsecoord.bisimulation_metric(np.zeros((2, 1, 3)), reward)
    with pytest.raises(ValueError, match="transition must be a 3-d array"):
        sparsecoord.bisimulation_metric(np.zeros((2, 2)), reward)
    with pytest.raises(ValueError, match=r"terminal must have shape \(S,\)"):
        sparsecoord.bisimulation_metric(transition, reward, terminal=[True])
    with pytest.raises(ValueError, match=r"c_t must be in \[0, 1\)"):
        sparsecoord.bisimulation_metric(transition, reward, c_t=1.0)
    with pytest.raises(ValueError, match="c_r must be finite and >= 0"):
        sparsecoord.bisimulation_metric(transition, reward, c_r=-1.0)
    with pytest.raises(ValueError, match="tol must be finite and > 0"):
        sparsecoord.bisimulation_metric(transition, reward, tol=0.0)
    with pytest.raises(ValueError, match=r"max_iter must be an integer in \[1, 1000000000\], got 0"):
        sparsecoord.bisimulation_metric(transition, reward, max_iter=0)


def test_bisimulation_raises_when_the_iteration_cap_is_hit():
    transition, reward = simple_mdp()
    with pytest.raises(RuntimeError, match="did not converge in max_iter = 3"):
        sparsecoord.bisimulation_metric(transition, reward, max_iter=3)


def test_empty_mdp():
    d = sparsecoord.bisimulation_metric(np.zeros((0, 4, 0)), np.zeros((0, 4)))
    assert d.shape == (0, 0)


# -- the move-distance ground metric as identification uses it --------------------------------
MAPS_WITH_WALLS = {name: sparsecoord.make_game(name) for name in ("CIT", "CMU", "rooms-12x20-a5-s3")}


@st.composite
def histograms_on_a_map(draw):
    game = MAPS_WITH_WALLS[draw(st.sampled_from(sorted(MAPS_WITH_WALLS)))]
    n = game.layout.n_states

    def histogram():
        states = draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=4, unique=True))
        weights = draw(st.lists(st.floats(0.05, 1.0), min_size=len(states), max_size=len(states)))
        h = np.zeros(n)
        h[states] = np.asarray(weights) / sum(weights)
        return h

    return game, histogram(), histogram()


@settings(max_examples=150, deadline=None)
@given(histograms_on_a_map())
def test_identification_moves_mass_over_the_same_distances_as_the_full_move_metric(case):
    # identification searches the map for the supports' distances only; it must give the
    # transport the full all-pairs move-distance matrix gives
    game, p, q = case
    cost = game.distances().astype(float)
    cost[cost < 0] = game.layout.n_states
    expected = sparsecoord.kantorovich(p, q, cost)
    assert sparsecoord._core.move_distance_kantorovich(game.layout, p, q) == pytest.approx(expected, abs=1e-9)


def test_the_move_distance_transport_checks_its_histograms():
    layout = MAPS_WITH_WALLS["CIT"].layout
    p = np.zeros(layout.n_states)
    p[0] = 1.0
    with pytest.raises(ValueError, match="one entry per state of the layout"):
        sparsecoord._core.move_distance_kantorovich(layout, p[:-1], p[:-1])
    with pytest.raises(ValueError, match="same positive total mass"):
        sparsecoord._core.move_distance_kantorovich(layout, p, 0.5 * p)
    with pytest.raises(ValueError, match="q must be nonnegative"):
        sparsecoord._core.move_distance_kantorovich(layout, p, -p)
