"""The paper report's statistics (sparsecoord.experiments.stats): intervals, tests, IQM."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats as scipy_stats

from sparsecoord.experiments.stats import bootstrap_ci, compare, equivalence, holm, interquartile_mean, stratified_iqm

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)


@given(st.lists(finite, min_size=1, max_size=12).map(lambda xs: xs * 4))
def test_iqm_is_the_25_percent_trimmed_mean_when_quarters_are_whole(values):
    assert interquartile_mean(values) == pytest.approx(scipy_stats.trim_mean(values, 0.25), rel=1e-9, abs=1e-6)


@given(st.lists(finite, min_size=1, max_size=30))
def test_iqm_lies_within_its_middle_half(values):
    ordered, n = sorted(values), len(values)
    iqm = interquartile_mean(values)
    assert ordered[int(n / 4)] - 1e-6 <= iqm <= ordered[math.ceil(3 * n / 4) - 1] + 1e-6


def test_iqm_ignores_the_outer_quarters():
    assert interquartile_mean([-1000, 1, 2, 3, 4, 5, 6, 1000]) == pytest.approx(3.5)
    assert interquartile_mean([7.0]) == 7.0


@settings(max_examples=50)
@given(st.lists(finite, min_size=2, max_size=20), st.integers(0, 2**32 - 1))
def test_bootstrap_interval_holds_the_mean_and_is_seeded(values, seed):
    low, high = bootstrap_ci(values, seed=seed, resamples=2_000)
    assert low - 1e-6 <= np.mean(values) <= high + 1e-6
    assert (low, high) == bootstrap_ci(values, seed=seed, resamples=2_000)


def test_bootstrap_interval_narrows_with_more_runs():
    rng = np.random.default_rng(1)
    few, many = rng.normal(size=10), rng.normal(size=1000)
    assert np.diff(bootstrap_ci(many)) < np.diff(bootstrap_ci(few)) / 3


def test_stratified_iqm_keeps_each_task_and_is_seeded():
    scores = {"TTG": [1.0, 1.1, 0.9], "CMU": [0.5, 0.6, 0.4], "ISR": [0.8, 0.8, 0.8]}
    point, low, high = stratified_iqm(scores, resamples=500, seed=3)
    assert low <= point <= high
    assert point == pytest.approx(interquartile_mean(sum(scores.values(), [])))
    assert (point, low, high) == stratified_iqm(scores, resamples=500, seed=3)


def _looped_stratified_iqm(scores, resamples, seed):
    """The definition, one resample at a time: every task redrawn in turn, pooled, IQM."""
    tasks = [np.asarray(v, dtype=float) for v in scores.values()]
    rng = np.random.default_rng(seed)
    draws = [interquartile_mean(np.concatenate([t[rng.integers(0, t.size, t.size)] for t in tasks]))
             for _ in range(resamples)]
    return (interquartile_mean(np.concatenate(tasks)), *np.quantile(draws, [0.025, 0.975]))


@settings(max_examples=30, deadline=None)
@given(st.lists(st.lists(finite, min_size=1, max_size=12), min_size=1, max_size=5), st.integers(0, 2**32 - 1),
       st.booleans())
def test_the_vectorised_stratified_bootstrap_is_the_loop_over_resamples(tasks, seed, equal_sizes):
    if equal_sizes:
        tasks = [task[:1] * len(tasks[0]) if len(task) < len(tasks[0]) else task[:len(tasks[0])] for task in tasks]
    scores = {k: task for k, task in enumerate(tasks)}
    expected = _looped_stratified_iqm(scores, 200, seed)
    got = stratified_iqm(scores, resamples=200, seed=seed)
    scale = max(1.0, max(abs(x) for task in tasks for x in task))
    if len({len(task) for task in tasks}) == 1:  # one index matrix: the same draws as the loop
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * scale)
    else:  # task by task: other draws of the same distribution, the same point estimate
        values = [x for task in tasks for x in task]
        assert got[0] == pytest.approx(expected[0], abs=1e-12 * scale)
        assert min(values) - 1e-9 * scale <= got[1] <= got[2] <= max(values) + 1e-9 * scale


def test_compare_matches_scipy_and_decides_direction():
    a, b = [5.9, 6.0, 6.1, 5.8, 6.2], [4.0, 4.1, 3.9, 4.2, 3.8]
    result = compare(a, b)
    assert result.welch_p == pytest.approx(scipy_stats.ttest_ind(a, b, equal_var=False).pvalue)
    assert result.mann_whitney_p == pytest.approx(scipy_stats.mannwhitneyu(a, b, alternative="two-sided").pvalue)
    assert result.a_better(0.05) and not result.b_better(0.05)
    assert result.b_better(0.05, higher_is_better=False)  # steps: fewer is better


def test_compare_without_spread():
    assert compare([1.0, 1.0], [1.0, 1.0]).mann_whitney_p == 1.0
    assert compare([1.0, 1.0], [0.0, 0.0]).a_better(0.05)


def test_overlapping_samples_are_not_significant():
    result = compare([1.0, 2.0, 3.0, 4.0], [1.5, 2.5, 3.5, 2.0])
    assert not result.a_better(0.05) and not result.b_better(0.05)


@pytest.mark.parametrize("bad", [[], [[1.0, 2.0]], [1.0, float("nan")], [float("inf")]])
def test_bad_samples_are_refused(bad):
    with pytest.raises(ValueError, match="values"):
        bootstrap_ci(bad)


def test_bad_levels_are_refused():
    with pytest.raises(ValueError, match=r"level must be in \(0, 1\), got 1.5"):
        bootstrap_ci([1.0, 2.0], level=1.5)


samples = st.lists(st.floats(min_value=-100, max_value=100, allow_nan=False), min_size=2, max_size=15)


@given(samples, st.floats(-100, 100), st.one_of(st.none(), st.floats(0.01, 20)), st.floats(0.01, 50))
@settings(max_examples=200, deadline=None)
def test_tost_is_equivalent_to_the_90_percent_interval_lying_inside_the_margin(ours, mean, std, margin):
    """Two one-sided tests at 5% succeed exactly when the 90% Welch interval of the difference
    lies strictly inside (-margin, margin)."""
    test = equivalence(ours, mean, std, 10, margin)
    if test.standard_error == 0:
        return
    half = scipy_stats.t.ppf(0.95, test.degrees_of_freedom) * test.standard_error
    inside = -margin < test.difference - half and test.difference + half < margin
    if abs(abs(test.difference) + half - margin) > 1e-9 * max(1.0, margin):  # not on the edge itself
        assert test.equivalent(0.05) == inside


def test_equivalence_uses_welchs_degrees_of_freedom_against_summary_statistics():
    ours = np.array([6.15, 6.20, 6.18, 6.22, 6.16, 6.19, 6.17, 6.21, 6.18, 6.14])
    test = equivalence(ours, 6.462, 0.096, 10, 0.15 * 6.462)
    other = np.array([6.462 + 0.096 * z for z in (-1.5, -1, -0.5, 0, 0, 0, 0, 0.5, 1, 1.5)])
    other = (other - other.mean()) / other.std(ddof=1) * 0.096 + 6.462  # exactly 6.462 ± 0.096
    welch = scipy_stats.ttest_ind(ours, other, equal_var=False)
    assert test.difference_p == pytest.approx(welch.pvalue, rel=1e-9)
    assert test.different(0.05) and test.within_margin and test.equivalent(0.05)


def test_equivalence_without_spread_is_exact():
    assert equivalence([5.0, 5.0], 5.0, 0.0, 10, 0.5).equivalent(0.05)
    far = equivalence([5.0, 5.0], 6.0, None, 10, 0.5)
    assert far.different(0.05) and not far.equivalent(0.05)


@given(st.lists(st.floats(0, 1), min_size=1, max_size=20))
def test_holm_adjustment_follows_its_definition(p):
    """adjusted_(i) = max over j <= i of min(1, (m - j + 1) p_(j)), in sorted order."""
    adjusted = holm(p)
    order = np.argsort(p, kind="stable")
    m = len(p)
    expected = np.empty(m)
    running = 0.0
    for rank, index in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[index]))
        expected[index] = running
    assert np.allclose(adjusted, expected) and np.all(adjusted >= np.asarray(p) - 1e-15)


@settings(max_examples=40, deadline=None)
@given(st.lists(finite, min_size=2, max_size=12), st.integers(0, 2**32 - 1), st.integers(1, 500))
def test_the_bootstrap_interval_is_the_one_drawn_afresh_for_each_sample(values, seed, resamples):
    """The shared index matrix gives bit for bit the interval of a generator seeded anew."""
    array = np.asarray(values)
    index = np.random.default_rng(seed).integers(0, array.size, size=(resamples, array.size))
    tail = (1.0 - 0.95) / 2.0  # as the interval computes it (not exactly 0.025)
    expected = np.quantile(array[index].mean(axis=1), [tail, 1.0 - tail])
    for _ in range(2):  # the second call reads the cached matrix
        assert bootstrap_ci(values, seed=seed, resamples=resamples) == (float(expected[0]), float(expected[1]))


@settings(max_examples=300, deadline=None)
@given(st.floats(-1e3, 1e3), st.one_of(st.floats(0.5, 1e4), st.just(math.inf)))
def test_the_t_tails_are_scipys_bit_for_bit(x, dof):
    from sparsecoord.experiments.stats import _t_cdf, _t_sf

    assert _t_sf(x, dof) == float(scipy_stats.t.sf(x, dof))
    assert _t_cdf(x, dof) == float(scipy_stats.t.cdf(x, dof))


ranked = st.lists(st.sampled_from([0.0, 0.5, 1.0, 2.0, 3.5, 7.0]) | finite, min_size=1, max_size=14)


def _assert_scipys_p_values(got, x, y):
    """``got`` (compare's result) holds the p-values of scipy's public tests on x and y, exactly
    (a NaN of scipy's, from constant samples, reads as 1)."""
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        welch = float(scipy_stats.ttest_ind(x, y, equal_var=False).pvalue)
        mann_whitney = float(scipy_stats.mannwhitneyu(x, y, alternative="two-sided").pvalue)
    assert got.welch_p == (1.0 if math.isnan(welch) else welch)
    assert got.mann_whitney_p == (1.0 if math.isnan(mann_whitney) else mann_whitney)


@settings(max_examples=300, deadline=None)
@given(ranked, ranked)
def test_compare_gives_the_p_values_of_scipys_public_tests_bit_for_bit(a, b):
    """Ties, tiny and constant samples included: the unwrapped tests are the public ones."""
    got = compare(a, b)
    x, y = np.asarray(a), np.asarray(b)
    if np.ptp(x) == 0 and np.ptp(y) == 0:
        return  # decided without a test
    _assert_scipys_p_values(got, x, y)


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 30), st.integers(1, 30), st.sampled_from([0, 2, 5, 1000]))
def test_the_tests_at_the_papers_sample_sizes_are_scipys_bit_for_bit(seed, n1, n2, levels):
    """Ten runs a cell (up to 30 here), values continuous or on a few levels (ties, as for
    steps and collisions): both p-values are those of scipy's public tests, exactly."""
    rng = np.random.default_rng(seed)
    draw = (lambda n: rng.normal(rng.normal(), 10.0 ** rng.integers(-3, 4), n)) if not levels else (
        lambda n: rng.integers(0, levels, n) * 0.25)
    x, y = draw(n1), draw(n2)
    if np.ptp(x) == 0 and np.ptp(y) == 0:
        return
    got = compare(x, y)
    _assert_scipys_p_values(got, x, y)


def test_comparing_runs_needs_no_scipy_stats_unless_a_small_sample_has_no_ties():
    """scipy.stats takes a second to import: only the exact distribution of U comes from it."""
    import subprocess
    import sys

    script = ("import sys, numpy as np; from sparsecoord.experiments.stats import compare, equivalence, bootstrap_ci;"
              "r = np.random.default_rng(0); compare(r.normal(size=10), r.normal(size=10));"
              "compare([1.0, 2.0, 2.0], [3.0, 4.0]); equivalence(r.normal(size=10), 0.5, 0.1, 10, 0.1);"
              "bootstrap_ci(r.normal(size=10)); print('scipy.stats' in sys.modules);"
              "compare([1.0, 2.0, 3.0], [4.0, 5.0]); print('scipy.stats' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "True"]
