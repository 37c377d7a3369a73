"""numpy's sums along a short axis, bit for bit, in a fraction of its time. Reducing each of
10,000 rows of two values (a run's curve over its agents, a bootstrap resample of ten runs),
or each of two columns of 5,000, costs numpy a pass of its iterator per row; here the same
additions are made in the same order, a whole column at a time. Property tests hold each to
numpy's own result (tests/test_reductions.py).

numpy sums the values of a row with pairwise summation: fewer than SEQUENTIAL one after the
other; up to BLOCK in eight running sums (every eighth value each), added pairwise, then the
rest one by one. Down the rows of a C-ordered array (a sum over axis 0) it adds row after row.
"""

from __future__ import annotations

import numpy as np

SEQUENTIAL = 8
BLOCK = 128


def sums_of_columns(columns: np.ndarray) -> np.ndarray:
    """``columns.T.sum(axis=1)`` of a C-ordered (rows, columns) matrix given as its columns:
    ``columns`` is (columns, rows), e.g. ``matrix.T`` or a gather made in that layout."""
    count = columns.shape[0]
    if not 0 < count <= BLOCK:
        return np.ascontiguousarray(columns.T).sum(axis=1)
    if count < SEQUENTIAL:
        total = columns[0].copy()  # numpy starts from -0.0, and -0.0 + x is x
        for k in range(1, count):
            total += columns[k]
        return total
    running = [columns[j].copy() for j in range(8)]
    whole = count - count % 8
    for start in range(8, whole, 8):
        for j in range(8):
            running[j] += columns[start + j]
    total = ((running[0] + running[1]) + (running[2] + running[3])) + ((running[4] + running[5]) + (running[6] + running[7]))
    for k in range(whole, count):
        total += columns[k]
    return total


def row_sums(matrix: np.ndarray) -> np.ndarray:
    """``matrix.sum(axis=1)`` of a 2-D float array (numpy's own unless C-ordered: it sums
    the rows of another layout otherwise)."""
    if not matrix.flags.c_contiguous:
        return matrix.sum(axis=1)
    return sums_of_columns(matrix.T)


def row_means(matrix: np.ndarray) -> np.ndarray:
    """``matrix.mean(axis=1)`` of a 2-D float array (numpy's own unless C-ordered: it sums
    the rows of another layout otherwise)."""
    if not matrix.flags.c_contiguous:
        return matrix.mean(axis=1)
    return sums_of_columns(matrix.T) / matrix.shape[1]


def sums_down(matrix: np.ndarray) -> np.ndarray:
    """``matrix.sum(axis=0)`` of a 2-D float array: each column of a C-ordered one with two
    columns or more added from its first row to its last (a running sum down the column, of
    which the last is kept); numpy's own otherwise (one column it sums pairwise)."""
    if matrix.shape[0] == 0 or matrix.shape[1] < 2 or not matrix.flags.c_contiguous:
        return matrix.sum(axis=0)
    return np.add.accumulate(np.ascontiguousarray(matrix.T), axis=1)[:, -1]


def stds_down(matrix: np.ndarray) -> np.ndarray:
    """``matrix.std(axis=0)`` of a C-ordered 2-D float array (ddof 0), by numpy's operations:
    the mean, the squared deviations, their mean, its square root."""
    rows = matrix.shape[0]
    deviations = matrix - sums_down(matrix) / rows
    deviations *= deviations
    return np.sqrt(sums_down(deviations) / rows)
