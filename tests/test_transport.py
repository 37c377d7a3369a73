"""The exact Kantorovich solver: against an LP oracle, closed forms, optimality certificates,
the batch form and input validation."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

import sparsecoord
from sparsecoord import _core
from sparsecoord.transport import MASS_BALANCE_TOLERANCE, TransportResult

FAST = settings(max_examples=60, deadline=None)


# ---- problem generators ---------------------------------------------------------------------


@st.composite
def histogram(draw, size, integer):
    """Masses with zeros and, for integer histograms, many ties; never all zero."""
    if integer:
        values = draw(st.lists(st.sampled_from([0, 0, 1, 1, 2, 3]), min_size=size, max_size=size))
    else:
        values = draw(
            st.lists(
                st.one_of(st.just(0.0), st.floats(1e-6, 1.0), st.sampled_from([0.25, 0.5])),
                min_size=size,
                max_size=size,
            )
        )
    masses = np.array(values, dtype=np.float64)
    if masses.sum() == 0:
        masses[draw(st.integers(0, size - 1))] = 1.0
    return masses


@st.composite
def transport_problem(draw, max_size=40):
    """(p, q, cost) with equal totals: integer-valued (degenerate, ties) or real-valued."""
    n = draw(st.integers(1, max_size))
    m = draw(st.integers(1, max_size))
    integer = draw(st.booleans())
    p = draw(histogram(n, integer))
    q = draw(histogram(m, integer))
    if integer:  # equal integer totals, exactly
        p, q = p * q.sum(), q * p.sum()
    else:
        q = q * (p.sum() / q.sum())
    kind = draw(st.sampled_from(["integer", "real", "line"]))
    if kind == "integer":
        cost = np.array(draw(st.lists(st.integers(0, 3), min_size=n * m, max_size=n * m)), float).reshape(n, m)
    elif kind == "real":
        seed = draw(st.integers(0, 2**32 - 1))
        cost = np.random.default_rng(seed).random((n, m))
    else:
        cost = np.abs(np.arange(n)[:, None] - np.arange(m)[None, :]).astype(float)
    return p, q, cost


def linprog_distance(p, q, cost):
    """The LP oracle, solved on data scaled to total mass 1 and largest cost 1 (HiGHS's
    tolerances are absolute)."""
    mass, top = p.sum(), max(float(cost.max(initial=0.0)), 1e-300)
    return mass * top * _linprog_distance(p / mass, q / q.sum(), cost / top)


def _linprog_distance(p, q, cost):
    n, m = cost.shape
    rows = np.kron(np.eye(n), np.ones((1, m)))  # sum_j X_ij = p_i
    cols = np.kron(np.ones((1, n)), np.eye(m))  # sum_i X_ij = q_j
    result = linprog(
        cost.ravel(),
        A_eq=np.vstack([rows, cols]),
        b_eq=np.concatenate([p, q * (p.sum() / q.sum())]),
        bounds=(0, None),
        method="highs",
        options={"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10},
    )
    assert result.status == 0, result.message
    return result.fun


def scale_of(p, cost):
    return max(p.sum() * float(cost.max(initial=0.0)), 1e-300)


def agrees(value, expected, scale):
    """Relative agreement 1e-9, with an absolute floor at 1e-10 of the problem's scale
    (total mass x largest cost), about the LP oracle's own feasibility tolerance."""
    return math.isclose(value, expected, rel_tol=1e-9, abs_tol=1e-10 * scale)


# ---- against the LP oracle --------------------------------------------------------------------


@FAST
@given(transport_problem())
def test_matches_linprog(problem):
    p, q, cost = problem
    expected = linprog_distance(p, q, cost)
    assert agrees(sparsecoord.kantorovich(p, q, cost), expected, scale_of(p, cost))


@FAST
@given(transport_problem(max_size=3))
def test_tiny_problems_match_linprog(problem):
    """1 x m, n x 1 and 2 x 2 supports take closed-form paths."""
    p, q, cost = problem
    result = sparsecoord.kantorovich(p, q, cost, return_plan=True)
    assert agrees(result.distance, linprog_distance(p, q, cost), scale_of(p, cost))
    assert (result.u[:, None] + result.v[None, :] - cost).max() <= 1e-12 * max(float(cost.max()), 1.0)
    np.testing.assert_allclose(result.plan.sum(axis=1), p, rtol=0, atol=1e-12 * p.sum())


@FAST
@given(transport_problem())
def test_plan_and_dual_potentials_certify_optimality(problem):
    """The plan is feasible and costs the distance; the potentials are dual feasible, reach the
    same objective and are tight wherever the plan moves mass."""
    p, q, cost = problem
    result = sparsecoord.kantorovich(p, q, cost, return_plan=True)
    assert isinstance(result, TransportResult)
    assert result.distance == sparsecoord.kantorovich(p, q, cost)
    scale, total = scale_of(p, cost), p.sum()
    assert result.plan.shape == cost.shape
    assert (result.plan >= 0).all()
    np.testing.assert_allclose(result.plan.sum(axis=1), p, rtol=0, atol=1e-12 * total)
    np.testing.assert_allclose(result.plan.sum(axis=0), q, rtol=0, atol=1e-12 * total)
    assert agrees(float((result.plan * cost).sum()), result.distance, scale)
    slack = result.u[:, None] + result.v[None, :] - cost
    assert slack.max() <= 1e-10 * max(float(cost.max()), 1.0)
    assert agrees(float(p @ result.u + q @ result.v), result.distance, scale)
    assert np.abs(slack[result.plan > 0]).max(initial=0.0) <= 1e-10 * max(float(cost.max()), 1.0)


def test_a_few_hundred_points_is_certified_optimal():
    """n = 300 with integer masses and costs (heavily degenerate): primal feasible, dual
    feasible and equal objectives prove optimality without an oracle."""
    rng = np.random.default_rng(7)
    n = 300
    p = rng.integers(0, 4, n).astype(float)
    q = rng.integers(0, 4, n).astype(float)
    p, q = p * q.sum(), q * p.sum()
    points = rng.integers(0, 10, (n, 2))
    cost = np.abs(points[:, None, :] - points[None, :, :]).sum(axis=2).astype(float)
    result = sparsecoord.kantorovich(p, q, cost, return_plan=True)
    np.testing.assert_allclose(result.plan.sum(axis=1), p, atol=1e-9)
    np.testing.assert_allclose(result.plan.sum(axis=0), q, atol=1e-9)
    assert (result.u[:, None] + result.v[None, :] - cost).max() <= 1e-9
    assert math.isclose(p @ result.u + q @ result.v, result.distance, rel_tol=1e-12)
    assert math.isclose(float((result.plan * cost).sum()), result.distance, rel_tol=1e-12)


# ---- closed forms -------------------------------------------------------------------------------


@FAST
@given(st.integers(1, 12), st.integers(1, 12), st.data())
def test_point_masses_cost_their_ground_distance(n, m, data):
    u, v = data.draw(st.integers(0, n - 1)), data.draw(st.integers(0, m - 1))
    cost = np.random.default_rng(data.draw(st.integers(0, 1000))).random((n, m))
    p, q = np.zeros(n), np.zeros(m)
    p[u], q[v] = 1.0, 1.0
    assert sparsecoord.kantorovich(p, q, cost) == cost[u, v]


@FAST
@given(st.integers(1, 30).flatmap(lambda n: st.tuples(histogram(n, False), histogram(n, False))))
def test_discrete_metric_gives_total_variation(pair):
    p, q = pair
    p, q = p / p.sum(), q / q.sum()
    distance = sparsecoord.kantorovich(p, q, sparsecoord.discrete_metric(len(p)))
    assert agrees(distance, 0.5 * np.abs(p - q).sum(), 1.0)


@FAST
@given(st.integers(1, 30).flatmap(lambda n: st.tuples(histogram(n, False), histogram(n, False))))
def test_line_metric_gives_l1_distance_of_cdfs(pair):
    p, q = pair
    p, q = p / p.sum(), q / q.sum()
    n = len(p)
    cost = np.abs(np.arange(n)[:, None] - np.arange(n)[None, :]).astype(float)
    expected = np.abs(np.cumsum(p) - np.cumsum(q))[:-1].sum()
    assert agrees(sparsecoord.kantorovich(p, q, cost), expected, float(n))


def test_equal_histograms_are_at_distance_zero():
    p = np.array([0.2, 0.0, 0.3, 0.5])
    cost = np.abs(np.arange(4)[:, None] - np.arange(4)[None, :]).astype(float)
    assert sparsecoord.kantorovich(p, p, cost) == 0.0


def test_constant_cost_moves_everything_at_that_cost():
    p = np.full(5, 0.2)
    q = np.array([0.0, 0.5, 0.5])
    assert math.isclose(sparsecoord.kantorovich(p, q, np.full((5, 3), 2.5)), 2.5, rel_tol=1e-15)


@FAST
@given(transport_problem(max_size=12))
def test_symmetric_under_transposition_and_homogeneous(problem):
    p, q, cost = problem
    distance = sparsecoord.kantorovich(p, q, cost)
    scale = scale_of(p, cost)
    assert agrees(sparsecoord.kantorovich(q, p, cost.T.copy()), distance, scale)
    assert agrees(sparsecoord.kantorovich(3.0 * p, 3.0 * q, cost), 3.0 * distance, 3.0 * scale)


# ---- edge cases ---------------------------------------------------------------------------------


def test_empty_histograms_are_at_distance_zero():
    cost = np.ones((3, 2))
    assert sparsecoord.kantorovich(np.zeros(3), np.zeros(2), cost) == 0.0
    result = sparsecoord.kantorovich(np.zeros(3), np.zeros(2), cost, return_plan=True)
    assert result.distance == 0.0 and not result.plan.any()
    assert sparsecoord.kantorovich(np.zeros(0), np.zeros(0), np.zeros((0, 0))) == 0.0


def test_single_points_on_either_side():
    cost = np.array([[1.0, 2.0, 4.0]])
    assert math.isclose(sparsecoord.kantorovich([1.0], [0.25, 0.25, 0.5], cost), 0.25 + 0.5 + 2.0)
    assert math.isclose(sparsecoord.kantorovich([0.25, 0.25, 0.5], [1.0], cost.T.copy()), 2.75)
    assert sparsecoord.kantorovich([2.0], [2.0], [[3.0]]) == 6.0


def test_potentials_are_dual_feasible_on_zero_mass_rows_and_columns():
    p = np.array([0.0, 0.5, 0.0, 0.5])
    q = np.array([0.3, 0.0, 0.7])
    cost = np.random.default_rng(3).random((4, 3))
    result = sparsecoord.kantorovich(p, q, cost, return_plan=True)
    assert (result.u[:, None] + result.v[None, :] <= cost + 1e-12).all()
    assert math.isclose(p @ result.u + q @ result.v, result.distance, rel_tol=1e-12)


@pytest.mark.parametrize("mass_scale, cost_scale", [(1e-300, 1.0), (1e300, 1.0), (1.0, 1e-300), (1.0, 1e300)])
def test_extreme_scales_keep_full_precision(mass_scale, cost_scale):
    p, q = np.array([0.3, 0.7, 0.0]), np.array([0.5, 0.25, 0.25])
    cost = np.abs(np.arange(3)[:, None] - np.arange(3)[None, :]).astype(float)
    expected = 0.45 * mass_scale * cost_scale
    assert math.isclose(sparsecoord.kantorovich(p * mass_scale, q * mass_scale, cost * cost_scale), expected,
                        rel_tol=1e-14)


def test_totals_within_the_tolerance_are_rescaled():
    p = np.array([0.5, 0.5])
    q = np.array([1.0, 0.0]) * (1 + 0.5 * MASS_BALANCE_TOLERANCE)
    cost = np.array([[0.0, 1.0], [1.0, 0.0]])
    result = sparsecoord.kantorovich(p, q, cost, return_plan=True)
    assert math.isclose(result.distance, 0.5, rel_tol=1e-15)
    assert math.isclose(result.plan.sum(), 1.0, rel_tol=1e-15)  # q rescaled to p's total


def test_accepts_lists_integers_float32_and_strided_arrays():
    cost = np.arange(16, dtype=float).reshape(4, 4)
    p = [1, 0, 0, 1]
    q = np.array([0, 1, 1, 0], dtype=np.int32)
    expected = sparsecoord.kantorovich(np.array(p, float), q.astype(float), cost)
    assert sparsecoord.kantorovich(p, q, cost) == expected
    assert sparsecoord.kantorovich(p, q, cost.tolist()) == expected
    assert sparsecoord.kantorovich(np.array(p, np.float32), q, cost) == expected
    wide = np.zeros((4, 8))
    wide[:, ::2] = cost
    assert sparsecoord.kantorovich(p, q, wide[:, ::2]) == expected
    assert sparsecoord.kantorovich(p, q, cost.T.copy().T) == expected


# ---- the batch form -----------------------------------------------------------------------------


def test_batch_matches_single_calls():
    rng = np.random.default_rng(11)
    k, n, m = 50, 6, 4
    P = rng.random((k, n)) * (rng.random((k, n)) < 0.7)
    Q = rng.random((k, m)) * (rng.random((k, m)) < 0.7)
    P[:, 0] += 0.1
    Q[:, 0] += 0.1
    Q *= (P.sum(axis=1) / Q.sum(axis=1))[:, None]
    cost = rng.random((n, m))
    batch = sparsecoord.kantorovich_batch(P, Q, cost)
    assert batch.shape == (k,) and batch.dtype == np.float64
    assert batch.tolist() == [sparsecoord.kantorovich(P[r], Q[r], cost) for r in range(k)]


def metric_cost(kind, n, seed):
    if kind == "line":
        return np.abs(np.arange(n)[:, None] - np.arange(n)[None, :]).astype(float)
    if kind == "discrete":
        return sparsecoord.discrete_metric(n)
    points = np.random.default_rng(seed).random((n, 2))  # Euclidean: rounding-level violations
    return np.sqrt(((points[:, None, :] - points[None, :, :]) ** 2).sum(axis=2))


@FAST
@given(
    st.integers(1, 12),
    st.integers(1, 6),
    st.sampled_from(["line", "discrete", "euclidean"]),
    st.booleans(),
    st.integers(0, 2**32 - 1),
)
def test_batch_on_metric_costs_moves_only_the_differences_and_stays_exact(n, k, kind, integer, seed):
    """A square quasi-metric cost lets the batch cancel the common mass first; the distances
    must not change (single calls solve the full problem)."""
    rng = np.random.default_rng(seed)
    if integer:
        P, Q = rng.integers(0, 3, (k, n)).astype(float), rng.integers(0, 3, (k, n)).astype(float)
        P[:, 0] += 1
        Q[:, -1] += 1
        P, Q = P * Q.sum(axis=1, keepdims=True), Q * P.sum(axis=1, keepdims=True)
    else:
        P = rng.random((k, n)) * (rng.random((k, n)) < 0.7) + 1e-9
        Q = rng.random((k, n)) * (rng.random((k, n)) < 0.7) + 1e-9
        Q *= P.sum(axis=1, keepdims=True) / Q.sum(axis=1, keepdims=True)
    Q[0] = P[0]  # identical rows: distance 0
    cost = metric_cost(kind, n, seed)
    batch = sparsecoord.kantorovich_batch(P, Q, cost)
    assert batch[0] == 0.0
    for r in range(k):
        assert agrees(batch[r], sparsecoord.kantorovich(P[r], Q[r], cost), scale_of(P[r], cost))
    assert agrees(batch[-1], linprog_distance(P[-1], Q[-1], cost), scale_of(P[-1], cost))


def test_batch_on_a_square_cost_that_breaks_the_triangle_inequality():
    cost = np.array([[0.0, 1.0, 5.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]])  # 0 -> 2 dearer than 0 -> 1 -> 2
    P = np.array([[0.5, 0.5, 0.0], [1.0, 0.0, 0.0]])
    Q = np.array([[0.0, 0.5, 0.5], [0.0, 0.0, 1.0]])
    expected = [sparsecoord.kantorovich(P[r], Q[r], cost) for r in range(2)]
    assert expected == [1.0, 5.0]
    assert sparsecoord.kantorovich_batch(P, Q, cost).tolist() == expected


def test_batch_metric_option():
    cost = metric_cost("line", 4, 0)
    P = np.array([[0.1, 0.2, 0.3, 0.4], [0.25, 0.25, 0.25, 0.25]])
    Q = P[::-1].copy()
    full = sparsecoord.kantorovich_batch(P, Q, cost, metric=False)
    for metric in (None, True):
        np.testing.assert_allclose(sparsecoord.kantorovich_batch(P, Q, cost, metric=metric), full, rtol=1e-14)
    broken = cost.copy()
    broken[0, 3] = 10.0
    with pytest.raises(ValueError, match="metric=True needs a square cost with zero diagonal"):
        sparsecoord.kantorovich_batch(P, Q, broken, metric=True)
    with pytest.raises(ValueError, match="metric=True"):
        sparsecoord.kantorovich_batch(P, Q[:, :3] * 4 / 3, cost[:, :3], metric=True)


def test_batch_of_nothing_and_of_lists():
    assert sparsecoord.kantorovich_batch(np.zeros((0, 3)), np.zeros((0, 2)), np.ones((3, 2))).shape == (0,)
    out = sparsecoord.kantorovich_batch([[1, 0]], [[0, 1]], [[0, 2], [2, 0]])
    assert out.tolist() == [2.0]


# ---- validation ---------------------------------------------------------------------------------

GOOD_P = np.array([0.5, 0.5])
GOOD_Q = np.array([0.25, 0.75])
GOOD_C = np.array([[0.0, 1.0], [1.0, 0.0]])


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf")])
@pytest.mark.parametrize("where", ["p", "q", "cost"])
def test_rejects_negative_nan_and_infinite_entries(bad, where):
    args = {"p": GOOD_P.copy(), "q": GOOD_Q.copy(), "cost": GOOD_C.copy()}
    args[where].flat[1] = bad
    for return_plan in (False, True):
        with pytest.raises(ValueError, match=rf"^{where}\[.*must be finite and >= 0"):
            sparsecoord.kantorovich(args["p"], args["q"], args["cost"], return_plan=return_plan)


def test_rejects_a_bad_cost_outside_the_supports_too():
    cost = GOOD_C.copy()
    cost[1, 0] = np.nan
    with pytest.raises(ValueError, match=r"cost\[1, 0\]"):
        sparsecoord.kantorovich([1.0, 0.0], [1.0, 0.0], cost)


def test_rejects_mismatched_totals_naming_the_tolerance():
    with pytest.raises(ValueError, match=r"sum\(p\) = 1 and sum\(q\) = 1\.1 must agree within a relative 1e-09"):
        sparsecoord.kantorovich(GOOD_P, GOOD_Q * 1.1, GOOD_C)
    with pytest.raises(ValueError, match="must agree"):
        sparsecoord.kantorovich(GOOD_P, GOOD_Q * (1 + 10 * MASS_BALANCE_TOLERANCE), GOOD_C)
    with pytest.raises(ValueError, match="must agree"):
        sparsecoord.kantorovich(np.zeros(2), GOOD_Q, GOOD_C)


def test_rejects_shape_mismatches():
    with pytest.raises(ValueError, match=r"cost must have shape \(len\(p\), len\(q\)\) = \(2, 3\), got \(2, 2\)"):
        sparsecoord.kantorovich(GOOD_P, [0.5, 0.25, 0.25], GOOD_C)
    with pytest.raises(ValueError, match="p must be a 1-d array"):
        sparsecoord.kantorovich([GOOD_P], GOOD_Q, GOOD_C)
    with pytest.raises(ValueError, match="cost must be a 2-d array"):
        sparsecoord.kantorovich(GOOD_P, GOOD_Q, GOOD_C.ravel())


def test_batch_rejects_bad_rows_naming_the_row():
    P = np.array([GOOD_P, GOOD_P, GOOD_P])
    Q = np.array([GOOD_Q, GOOD_Q, -GOOD_Q])
    with pytest.raises(ValueError, match=r"row 2 of P and Q: q\[0\] = -0\.25"):
        sparsecoord.kantorovich_batch(P, Q, GOOD_C)
    with pytest.raises(ValueError, match="same number of rows"):
        sparsecoord.kantorovich_batch(P, Q[:2], GOOD_C)
    with pytest.raises(ValueError, match=r"cost must have shape \(P.shape\[1\], Q.shape\[1\]\)"):
        sparsecoord.kantorovich_batch(P, Q, np.ones((3, 2)))
    with pytest.raises(ValueError, match=r"cost\[0, 1\]"):
        sparsecoord.kantorovich_batch(P, np.array([GOOD_Q] * 3), [[0, -1], [1, 0]])


def test_hitting_the_pivot_cap_is_an_error_not_a_wrong_answer():
    rng = np.random.default_rng(5)
    p, q = rng.random(30), rng.random(30)
    q *= p.sum() / q.sum()
    cost = rng.random((30, 30))
    distance, *_, pivots = _core.transport(p, q, cost, 0)
    assert pivots > 1
    with pytest.raises(RuntimeError, match="pivot"):
        _core.transport(p, q, cost, max_pivots=1)
    # the cap does not leak into later solves on the same thread
    assert _core.transport(p, q, cost, 0)[0] == pytest.approx(distance, rel=1e-12)
    with pytest.raises(ValueError, match="max_pivots must be >= 0"):
        _core.transport(p, q, cost, max_pivots=-1)


# -- hostile input (issue 10): every input is solved exactly or refused with ValueError/TypeError
def hostile_array():
    entries = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5),
                        st.sampled_from([2**70, -(2**70), True, 1e308, 5e-324]))
    shapes = st.lists(st.integers(0, 4), min_size=0, max_size=3)
    return st.one_of(
        shapes.flatmap(lambda shape: st.lists(entries, min_size=int(np.prod(shape)), max_size=int(np.prod(shape)))
                       .map(lambda flat: np.array(flat, dtype=object).reshape(shape) if shape else
                            (flat[0] if flat else 0.0))),
        st.sampled_from(["abc", None, [[1, 2], [3]], {"p": 1}, np.array(["1", "2"]), np.array([1 + 2j]),
                         np.zeros((2, 2), dtype=np.float32)[:, :1]]),
    )


@FAST
@given(p=hostile_array(), q=hostile_array(), cost=hostile_array())
def test_any_input_is_solved_or_refused_with_a_value_or_type_error(p, q, cost):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a cast that drops information (complex, ...) is a failure
            distance = sparsecoord.kantorovich(p, q, cost)
    except (ValueError, TypeError) as exc:
        assert str(exc)
        return
    assert math.isfinite(distance) and distance >= 0


@FAST
@given(P=hostile_array(), Q=hostile_array(), cost=hostile_array())
def test_any_batch_is_solved_or_refused_with_a_value_or_type_error(P, Q, cost):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            distances = sparsecoord.kantorovich_batch(P, Q, cost)
    except (ValueError, TypeError) as exc:
        assert str(exc)
        return
    assert np.all(np.isfinite(distances)) and np.all(distances >= 0)
