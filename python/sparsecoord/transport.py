"""Exact Kantorovich (earth mover's) distance and the ground metrics it is taken under.

The Kantorovich distance between histograms ``p`` and ``q`` under a ground cost ``C`` is the
optimal value of the transport LP::

    K_C(p, q) = min  sum_ij X_ij C_ij   over  X >= 0,  X 1 = p,  X^T 1 = q.

It is the transition term of the model difference degree (paper eq. 4) and of the Ferns et
al. bisimulation metric. The C++ core solves it *exactly* with a network simplex on the
positive-mass supports (no entropic smoothing); see ``docs/transport.md``.

Input rules, enforced with ``ValueError``:

* masses and costs are finite and ``>= 0``; shapes match: ``cost`` is ``(len(p), len(q))``;
* the totals agree within a relative ``MASS_BALANCE_TOLERANCE`` (1e-9):
  ``|sum(p) - sum(q)| <= 1e-9 * max(sum(p), sum(q))``; within it, ``q`` is rescaled to
  ``p``'s total. Histograms need not be normalised;
* two all-zero histograms are at distance 0 (the empty transport); one empty and one not is
  a total mismatch.
"""

from __future__ import annotations

import numbers
import operator
from typing import Any, NamedTuple, Optional, Union, overload

import numpy as np

from sparsecoord import _core
from sparsecoord.limits import MAX_COUNT

try:  # Python >= 3.8
    from typing import Literal
except ImportError:  # pragma: no cover
    from typing_extensions import Literal  # type: ignore

__all__ = [
    "MASS_BALANCE_TOLERANCE",
    "TransportResult",
    "bisimulation_metric",
    "discrete_metric",
    "kantorovich",
    "kantorovich_batch",
]

#: Largest allowed ``|sum(p) - sum(q)| / max(sum(p), sum(q))``.
MASS_BALANCE_TOLERANCE: float = _core.MASS_BALANCE_TOLERANCE


class TransportResult(NamedTuple):
    """An optimal transport between ``p`` (n) and ``q`` (m).

    ``plan`` is the optimal coupling (n, m): row sums ``p``, column sums ``q`` (rescaled to
    ``p``'s total), ``sum(plan * cost) == distance``. ``u`` (n) and ``v`` (m) are optimal
    dual potentials: ``u[i] + v[j] <= cost[i, j]`` everywhere (to about 1e-12 of the largest
    cost), with equality where ``plan > 0``, and ``p @ u + q @ v == distance``.
    """

    distance: float
    plan: np.ndarray
    u: np.ndarray
    v: np.ndarray
    pivots: int  # simplex pivots after the greedy start (diagnostic)


def _float_array(value: Any, name: str, ndim: int) -> np.ndarray:
    """``value`` as a contiguous float64 array of ``ndim`` dimensions; anything that is not
    real numbers (strings, complex values, None, ragged lists) is refused, never cast."""
    try:
        raw = np.asarray(value)
    except ValueError as exc:  # ragged nested lists
        raise ValueError(f"{name} must be a {ndim}-d array of real numbers ({exc})") from None
    if raw.dtype == object:
        if not all(isinstance(x, numbers.Real) for x in raw.flat):
            bad = next(x for x in raw.flat if not isinstance(x, numbers.Real))
            raise TypeError(f"{name} must hold real numbers, got {type(bad).__name__} {bad!r}")
    elif raw.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, got an array of dtype {raw.dtype}")
    if raw.ndim != ndim:
        raise ValueError(f"{name} must be a {ndim}-d array, got shape {raw.shape}")
    return np.ascontiguousarray(raw, dtype=np.float64)


@overload
def kantorovich(p: Any, q: Any, cost: Any, *, return_plan: Literal[False] = ...) -> float: ...
@overload
def kantorovich(p: Any, q: Any, cost: Any, *, return_plan: Literal[True]) -> TransportResult: ...


def kantorovich(p: Any, q: Any, cost: Any, *, return_plan: bool = False) -> Union[float, TransportResult]:
    """Exact Kantorovich distance between histograms ``p`` (n) and ``q`` (m) under ``cost``
    (n, m).

    With ``return_plan=True`` returns a :class:`TransportResult` (distance, optimal plan,
    dual potentials ``u`` and ``v``, pivots) instead of the float. Raises ``ValueError`` for
    invalid input (see the module docstring) and ``RuntimeError`` if the simplex hits its
    pivot cap (a safety net; not expected to happen).
    """
    if return_plan:
        args = (_float_array(p, "p", 1), _float_array(q, "q", 1), _float_array(cost, "cost", 2))
        distance, plan, u, v, pivots = _core.transport(*args, 0)  # 0: the automatic pivot cap
        return TransportResult(distance, plan, u, v, pivots)
    try:  # fast path: float64 contiguous arrays go straight to C++
        return _core.kantorovich(p, q, cost)
    except TypeError:
        pass
    return _core.kantorovich(_float_array(p, "p", 1), _float_array(q, "q", 1), _float_array(cost, "cost", 2))


def kantorovich_batch(P: Any, Q: Any, cost: Any, *, metric: Optional[bool] = None) -> np.ndarray:
    """Kantorovich distances of many pairs under one ground cost, in one call.

    ``P`` is (k, n), ``Q`` is (k, m), ``cost`` is (n, m); returns the k distances
    ``K(P[r], Q[r])``. The solves run in C++ with the GIL released (Ctrl-C still stops them).
    Every row pair follows the rules of :func:`kantorovich`; an invalid one raises
    ``ValueError`` naming its row.

    When ``cost`` is a quasi-metric on one point set (square, zero diagonal, triangle
    inequality up to 1e-12 of its largest entry -- true of every ground metric in
    sparsecoord), the mass a pair has in common can stay in place, so only ``(p - q)+`` is
    transported to ``(q - p)+``: the same distance from a problem about half the size.
    ``metric=None`` (default) uses this when the O(n^3) test is cheap next to the batch
    (n <= 8 k) and passes; ``metric=True`` always tests and raises ``ValueError`` if the cost
    is not such a metric; ``metric=False`` never uses it.
    """
    try:
        return _core.kantorovich_batch(P, Q, cost, metric)
    except TypeError:
        pass
    return _core.kantorovich_batch(
        _float_array(P, "P", 2), _float_array(Q, "Q", 2), _float_array(cost, "cost", 2), metric
    )


def discrete_metric(n: int) -> np.ndarray:
    """The 0/1 metric on ``n`` states (ones off the diagonal). Under it the Kantorovich
    distance is the total-variation distance ``sum(|p - q|) / 2``."""
    return _core.discrete_metric(operator.index(n))


def bisimulation_metric(
    transition: Any,
    reward: Any,
    *,
    terminal: Optional[Any] = None,
    c_r: float = 1.0,
    c_t: float = 0.9,
    tol: float = 1e-10,
    max_iter: int = 10_000,
) -> np.ndarray:
    """The Ferns et al. (2004) bisimulation metric of a finite MDP.

    The fixed point of ``d(s, t) = max_a c_r |R(s,a) - R(t,a)| + c_t K_d(T(s,a), T(t,a))``,
    iterated from ``d = 0`` until no entry changes by ``tol`` or more (then ``d`` is within
    ``tol * c_t / (1 - c_t)`` of the fixed point); each Kantorovich term is exact.

    ``transition`` is (S, A, S) with ``transition[s, a]`` the next-state distribution (each
    must sum to 1 within 1e-9), ``reward`` is (S, A). States flagged in ``terminal`` (S,
    bool) are absorbing with reward 0 for every action, whatever their rows hold — as
    :class:`sparsecoord.SoloModel` stores the goal. Requires ``c_r >= 0`` and
    ``0 <= c_t < 1``. Raises ``ValueError`` for invalid input and ``RuntimeError`` when
    ``max_iter`` sweeps do not reach ``tol``. Returns the (S, S) metric.
    """
    flags = None if terminal is None else np.ascontiguousarray(np.asarray(terminal, dtype=bool), dtype=np.uint8)
    if flags is not None and flags.ndim != 1:
        raise ValueError(f"terminal must be a 1-d array of flags, got shape {flags.shape}")
    metric, _sweeps = _core.bisimulation_metric(
        _float_array(transition, "transition", 3),
        _float_array(reward, "reward", 2),
        flags,
        _real("c_r", c_r),
        _real("c_t", c_t),
        _real("tol", tol),
        _count("max_iter", max_iter),
    )
    return metric


def _real(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    return float(value)


def _count(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}")
    if not 1 <= int(value) <= MAX_COUNT:
        raise ValueError(f"{name} must be an integer in [1, {MAX_COUNT}], got {int(value)}")
    return int(value)
