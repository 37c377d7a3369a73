"""numpy's sums along a short axis (sparsecoord.experiments.reductions): each the result of
numpy's own reduction bit for bit, whatever the shape, layout, magnitudes and signs."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sparsecoord.experiments import reductions


def _matrix(seed, rows, columns, layout):
    rng = np.random.default_rng(seed)
    values = rng.normal(size=(rows, columns)) * 10.0 ** rng.integers(-8, 9, size=(rows, columns))
    if layout == "fortran":
        return np.asfortranarray(values)
    if layout == "strided":
        return np.repeat(values, 2, axis=0)[::2]
    return values


shapes = st.tuples(st.integers(0, 2**32 - 1), st.integers(1, 2_000), st.integers(1, 140),
                   st.sampled_from(["c", "fortran", "strided"]))


@settings(max_examples=150, deadline=None)
@given(shapes)
def test_row_sums_and_means_are_numpys(shape):
    matrix = _matrix(*shape)
    assert np.array_equal(reductions.row_sums(matrix), matrix.sum(axis=1))
    assert np.array_equal(reductions.row_means(matrix), matrix.mean(axis=1))


@settings(max_examples=150, deadline=None)
@given(shapes)
def test_sums_and_stds_down_the_columns_are_numpys(shape):
    matrix = _matrix(*shape)
    assert np.array_equal(reductions.sums_down(matrix), matrix.sum(axis=0))
    assert np.array_equal(reductions.stds_down(matrix), matrix.std(axis=0))


@pytest.mark.parametrize("columns", [1, 2, 7, 8, 9, 10, 16, 17, 128, 129, 300])
def test_a_gather_made_column_by_column_sums_as_its_rows(columns):
    """The bootstrap's layout: an (columns, rows) gather whose columns are the resamples."""
    rng = np.random.default_rng(columns)
    values = rng.normal(size=columns) * 10.0 ** rng.integers(-8, 9, size=columns)
    index = rng.integers(0, columns, size=(5_000, columns))
    gathered = values[np.ascontiguousarray(index.T)]
    assert np.array_equal(reductions.sums_of_columns(gathered), values[index].sum(axis=1))


def test_the_report_curves_measures_are_numpys():
    """A learning curve's spread and collisions as the claims read them: numpy's numbers."""
    from sparsecoord.experiments.paper import curve_statistic

    curve = np.abs(_matrix(3, 10_000, 2, "c"))
    assert curve_statistic("curve_spread", curve) == float(curve[5_000:].std(axis=0).mean())
    assert curve_statistic("learning_collisions", curve) == float(curve.sum(axis=1).mean())
