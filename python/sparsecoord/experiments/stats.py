"""Statistics that can carry a claim: bootstrap confidence intervals, two-sided tests of
"A does better than B" with Holm's correction over a report's tests, the equivalence of our
runs with a value the paper reports as mean ± std over its runs (two one-sided tests), and the
interquartile mean of normalised scores over games with a stratified bootstrap interval (the
aggregate rliable recommends for few runs per task).

Every resampling draws from ``numpy.random.default_rng(seed)``: the same seed gives the same
intervals. The tests' distributions come from scipy.special (extra ``paper``); Welch's and
Mann-Whitney's statistics are computed here by the operations of scipy.stats' tests, which a
property test holds them to bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Mapping, Sequence, Tuple

import numpy as np

from sparsecoord.experiments.reductions import sums_of_columns

LEVEL = 0.95  # of every confidence interval
RESAMPLES = 10_000  # bootstrap resamples


def _values(values: Sequence[float], name: str = "values") -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.ndim != 1 or array.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D sequence of numbers, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite numbers")
    return array


def _check_level(level: float) -> None:
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), got {level}")


def bootstrap_ci(values: Sequence[float], *, level: float = LEVEL, resamples: int = RESAMPLES,
                 seed: int = 0) -> Tuple[float, float]:
    """Percentile bootstrap interval of the mean of ``values`` (a single value: itself)."""
    array = _values(values)
    _check_level(level)
    # the mean of each resample (a column of the index): numpy's mean over each row of
    # array[index.T], bit for bit (reductions.sums_of_columns), a third of its time
    means = sums_of_columns(array[_resample_index(array.size, resamples, seed)]) / array.size
    tail = (1.0 - level) / 2.0
    low, high = np.quantile(means, [tail, 1.0 - tail])
    return float(low), float(high)


@lru_cache(maxsize=8)
def _resample_index(size: int, resamples: int, seed: int) -> np.ndarray:
    """The indices a bootstrap of ``size`` values draws from ``default_rng(seed)``, one
    resample a column: the transpose (size, resamples) of the (resamples, size) matrix drawn.
    The same for every sample of that size, so drawn once (a report takes hundreds of
    intervals of 10 runs each). Read-only, as it is shared."""
    index = np.ascontiguousarray(np.random.default_rng(seed).integers(0, size, size=(resamples, size)).T)
    index.flags.writeable = False
    return index


def interquartile_mean(values: Sequence[float]) -> float:
    """The mean of the middle 50% of ``values`` (25% trimmed from each end, fractional
    observations weighted as rliable does)."""
    array = _values(values)
    return float(_iqm_rows(array[np.newaxis, :])[0])


def _iqm_weights(n: int) -> np.ndarray:
    """Weights of a 25%-trimmed mean of n sorted values with fractional end weights: the mass
    each value has in [n/4, 3n/4]."""
    edges = np.arange(n + 1, dtype=float)
    low, high = n / 4.0, 3.0 * n / 4.0
    return np.clip(np.minimum(edges[1:], high) - np.maximum(edges[:-1], low), 0.0, None)


def _iqm_rows(rows: np.ndarray) -> np.ndarray:
    """The interquartile mean of each row of ``rows``."""
    weights = _iqm_weights(rows.shape[1])
    return np.sort(rows, axis=1) @ weights / weights.sum()


def stratified_iqm(scores: Mapping[Any, Sequence[float]], *, level: float = LEVEL, resamples: int = RESAMPLES,
                   seed: int = 0) -> Tuple[float, float, float]:
    """IQM of every score pooled over tasks, with a stratified bootstrap interval: each
    resample redraws the runs of every task (game) separately, so each task keeps its weight."""
    tasks = [_values(v, f"scores of {task}") for task, v in scores.items()]
    if not tasks:
        raise ValueError("scores must hold at least one task")
    _check_level(level)
    point = interquartile_mean(np.concatenate(tasks))
    draws = _iqm_rows(np.concatenate(_stratified_resamples(tasks, resamples, np.random.default_rng(seed)), axis=1))
    tail = (1.0 - level) / 2.0
    low, high = np.quantile(draws, [tail, 1.0 - tail])
    return point, float(low), float(high)


def _stratified_resamples(tasks: Sequence[np.ndarray], resamples: int, rng: np.random.Generator) -> list:
    """Per task, a (resamples, its runs) matrix of its values redrawn with replacement. Tasks of
    one size share one index matrix (resample, task, run): the draws come in the order a loop over
    resamples, then tasks, would take them."""
    sizes = {t.size for t in tasks}
    if len(sizes) == 1:
        index = rng.integers(0, sizes.pop(), size=(resamples, len(tasks), tasks[0].size))
        return [t[index[:, k, :]] for k, t in enumerate(tasks)]
    return [t[rng.integers(0, t.size, size=(resamples, t.size))] for t in tasks]


@dataclass(frozen=True)
class Comparison:
    """Two samples, A and B, compared by two-sided tests."""

    mean_a: float
    mean_b: float
    welch_p: float  # Welch's unequal-variance t-test
    mann_whitney_p: float  # Mann-Whitney U (the verdicts use this one: no normality assumed)

    @property
    def difference(self) -> float:
        return self.mean_a - self.mean_b

    def a_better(self, alpha: float, higher_is_better: bool = True) -> bool:
        """A is significantly better than B at level ``alpha``."""
        ahead = self.difference > 0 if higher_is_better else self.difference < 0
        return ahead and self.mann_whitney_p < alpha

    def b_better(self, alpha: float, higher_is_better: bool = True) -> bool:
        ahead = self.difference < 0 if higher_is_better else self.difference > 0
        return ahead and self.mann_whitney_p < alpha


def compare(a: Sequence[float], b: Sequence[float]) -> Comparison:
    """Welch's t-test and the Mann-Whitney U test of A against B, both two-sided. Samples
    without spread: p = 1 when they are equal, 0 when they differ (scipy gives NaN)."""
    x, y = _values(a, "a"), _values(b, "b")
    if np.ptp(x) == 0 and np.ptp(y) == 0:
        p = 1.0 if x[0] == y[0] else 0.0
        return Comparison(float(x.mean()), float(y.mean()), p, p)
    return Comparison(float(x.mean()), float(y.mean()), _p(_welch_p(x, y)), _p(_mann_whitney_p(x, y)))


def _welch_p(x: np.ndarray, y: np.ndarray) -> float:
    """The two-sided p-value of Welch's t-test, by the operations of
    ``scipy.stats.ttest_ind(x, y, equal_var=False)`` (a property test holds the two bit for
    bit): two samples need neither its array-API dispatch nor scipy.stats itself, whose import
    took a second of the report."""
    with np.errstate(divide="ignore", invalid="ignore"):  # one value: a variance of 0/0, p NaN as scipy's
        vn1, vn2 = _sample_variance(x) / x.size, _sample_variance(y) / y.size
        dof = (vn1 + vn2) ** 2 / (vn1 ** 2 / (x.size - 1) + vn2 ** 2 / (y.size - 1))
        t = np.divide(np.mean(x) - np.mean(y), np.sqrt(vn1 + vn2))
    return 2 * _t_sf(float(np.abs(t)), 1.0 if np.isnan(dof) else float(dof))


def _sample_variance(x: np.ndarray) -> np.float64:
    """The variance with ddof 1, as scipy's tests take it: the mean square deviation times
    n / (n - 1)."""
    n = np.float64(x.size)
    return np.mean((x - np.mean(x, keepdims=True)) ** 2) * (n / (n - 1))


#: samples at most this large without ties get the exact distribution of U (scipy's 'auto')
EXACT_U = 8


def _mann_whitney_p(x: np.ndarray, y: np.ndarray) -> float:
    """The two-sided p-value of the Mann-Whitney U test as ``scipy.stats.mannwhitneyu`` gives
    it: the normal approximation with the tie and continuity corrections, computed here by its
    operations (the ranks and U are exact half-integers); for a sample of at most EXACT_U runs
    without ties, the exact distribution, from scipy."""
    n1, n2 = x.size, y.size
    values, inverse, counts = np.unique(np.concatenate([x, y]), return_inverse=True, return_counts=True)
    if (n1 <= EXACT_U or n2 <= EXACT_U) and counts.max() == 1:
        return float(_unwrapped(_scipy_stats().mannwhitneyu)(x, y, alternative="two-sided").pvalue)
    ranks = (np.cumsum(counts) - counts) + (counts + 1) / 2.0  # the average rank of each value
    u1 = np.sum(ranks[inverse[:n1]]) - n1 * (n1 + 1) / 2
    u = np.maximum(u1, n1 * n2 - u1)
    ties = np.sum(counts.astype(np.float64) ** 3 - counts)
    n = n1 + n2
    spread = np.sqrt(n1 * n2 / 12 * ((n + 1) - ties / (n * (n - 1))))
    z = (u - n1 * n2 / 2 - 0.5) / spread
    return float(np.clip(2 * _normal_sf(float(z)), 0.0, 1.0))


def _normal_sf(z: float) -> float:
    """The standard normal survival function, as scipy's test takes it (``ndtr(-z)``)."""
    return float(_scipy_special().ndtr(-z))


@dataclass(frozen=True)
class Equivalence:
    """Our runs against a reported mean ± std over ``paper_runs`` runs (std None: a number
    read off a figure or quoted, taken as exact): the difference of means, its standard
    error and Welch degrees of freedom, the two-sided p-value of "the means differ" and the
    p-value of the two one-sided tests (TOST) of "they are within ``margin`` of each other"."""

    difference: float
    margin: float
    standard_error: float
    degrees_of_freedom: float
    difference_p: float
    equivalence_p: float

    @property
    def within_margin(self) -> bool:
        return abs(self.difference) <= self.margin

    def equivalent(self, alpha: float) -> bool:
        return self.equivalence_p < alpha

    def different(self, alpha: float) -> bool:
        return self.difference_p < alpha


def equivalence(ours: Sequence[float], paper_mean: float, paper_std: Any, paper_runs: int,
                margin: float) -> Equivalence:
    """Welch's two-sample comparison of ``ours`` with the paper's summary statistics (one
    sample against a fixed value when ``paper_std`` is None), and TOST at +-``margin``."""
    x = _values(ours, "ours")
    if not margin >= 0:
        raise ValueError(f"margin must be >= 0, got {margin}")
    n = x.size
    variance = float(np.var(x, ddof=1)) / n if n > 1 else 0.0
    paper_variance = 0.0 if paper_std is None else float(paper_std) ** 2 / paper_runs
    se = float(np.sqrt(variance + paper_variance))
    difference = float(x.mean() - paper_mean)
    if se == 0.0:  # no spread on either side: the difference is exact
        p_diff = 1.0 if difference == 0 else 0.0
        p_equiv = 0.0 if abs(difference) <= margin else 1.0
        return Equivalence(difference, margin, 0.0, float("inf"), p_diff, p_equiv)
    terms = [(variance, n - 1)] + ([] if paper_std is None else [(paper_variance, paper_runs - 1)])
    denominator = sum(v ** 2 / dof for v, dof in terms if dof > 0 and v > 0)
    dof = (se ** 4 / denominator) if denominator > 0 else float("inf")
    p_diff = float(2 * _t_sf(abs(difference) / se, dof))
    p_lower = float(_t_sf((difference + margin) / se, dof))  # H0: difference <= -margin
    p_upper = float(_t_cdf((difference - margin) / se, dof))  # H0: difference >= +margin
    return Equivalence(difference, margin, se, dof, _p(p_diff), _p(max(p_lower, p_upper)))


def holm(p_values: Sequence[float]) -> np.ndarray:
    """Holm's step-down adjustment of ``p_values`` (family-wise error rate), in their order."""
    p = np.asarray(p_values, dtype=float)
    if p.size == 0:
        return p
    order = np.argsort(p, kind="stable")
    scaled = (p.size - np.arange(p.size)) * p[order]
    adjusted = np.empty_like(p)
    adjusted[order] = np.minimum(1.0, np.maximum.accumulate(scaled))
    return adjusted


def _unwrapped(test: Any) -> Any:
    """A scipy test without the wrapper that broadcasts its samples along an axis and applies
    its NaN policy: two finite 1-D samples need neither, and the wrapper took two thirds of a
    test's time. The same p-values (a property test holds them to the public functions)."""
    return getattr(test, "__wrapped__", test)


def _t_sf(x: float, dof: float) -> float:
    """Student's t survival function, as ``scipy.stats.t.sf(x, dof)`` computes it
    (``stdtr(dof, -x)``) without the distribution object's argument checks, which cost a
    hundred times the evaluation."""
    return _t_cdf(-x, dof)


def _t_cdf(x: float, dof: float) -> float:
    """Student's t distribution function, as ``scipy.stats.t.cdf(x, dof)`` computes it."""
    return float(_scipy_special().stdtr(dof, x))


def _p(value: Any) -> float:
    value = float(value)
    return 1.0 if np.isnan(value) else value


def _scipy_stats() -> Any:
    try:
        from scipy import stats
    except ImportError as exc:
        raise ImportError(SCIPY_MISSING) from exc
    return stats


def _scipy_special() -> Any:
    try:
        from scipy import special
    except ImportError as exc:
        raise ImportError(SCIPY_MISSING) from exc
    return special


SCIPY_MISSING = "the paper's statistics need scipy: pip install 'sparsecoord[paper]'"

