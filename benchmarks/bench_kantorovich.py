"""Per-call time of the exact Kantorovich distance: sparsecoord (single call and batch per
pair) against POT's ``ot.emd2`` and SciPy's ``linprog(method="highs")``, measured on the same
problems in the same run.

Problems: random dense histograms (every entry positive, normalised) on n points of a square
grid, with the Euclidean distance between the points as the cost. "batch" is
``kantorovich_batch`` as called by default: the cost is a metric, so each pair's common mass
is cancelled first; "batch-full" is ``metric=False``, every pair solved in full (what any
cost gets). Times are per pair.

    python benchmarks/bench_kantorovich.py               # n = 2 4 5 8 16 64 256
    python benchmarks/bench_kantorovich.py --sizes 4 8 --budget 0.5

Not a test: timings on a shared machine drift; compare the ratios within one run.
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Callable, List, Sequence, Tuple

import numpy as np

import sparsecoord

try:
    import ot
except ImportError:  # pragma: no cover
    ot = None
try:
    from scipy.optimize import linprog
except ImportError:  # pragma: no cover
    linprog = None

SIZES = (2, 4, 5, 8, 16, 64, 256)


def grid_cost(n: int) -> np.ndarray:
    side = math.ceil(math.sqrt(n))
    points = np.array([(k // side, k % side) for k in range(n)], dtype=float)
    return np.sqrt(((points[:, None, :] - points[None, :, :]) ** 2).sum(axis=2))


def problems(n: int, count: int, rng: np.random.Generator) -> Tuple[np.ndarray, np.ndarray]:
    P = rng.random((count, n)) + 1e-3
    Q = rng.random((count, n)) + 1e-3
    return P / P.sum(axis=1, keepdims=True), Q / Q.sum(axis=1, keepdims=True)


def per_call(run: Callable[[int], object], count: int, budget: float) -> Tuple[float, int]:
    """Seconds per call of run(k) cycling over the count problems, for about `budget` s."""
    calls, start = 0, time.perf_counter()
    while True:
        for k in range(count):
            run(k)
        calls += count
        elapsed = time.perf_counter() - start
        if elapsed >= budget:
            return elapsed / calls, calls


def linprog_distance(p: np.ndarray, q: np.ndarray, cost: np.ndarray) -> float:
    n, m = cost.shape
    a_eq = np.vstack([np.kron(np.eye(n), np.ones((1, m))), np.kron(np.ones((1, n)), np.eye(m))])
    result = linprog(cost.ravel(), A_eq=a_eq, b_eq=np.concatenate([p, q]), bounds=(0, None), method="highs")
    return result.fun


def measure(n: int, budget: float, rng: np.random.Generator) -> dict:
    count = 64 if n <= 64 else 8
    P, Q = problems(n, count, rng)
    cost = grid_cost(n)
    rows = [(P[k], Q[k]) for k in range(count)]
    ours = np.array([sparsecoord.kantorovich(p, q, cost) for p, q in rows])
    row: dict = {"n": n}
    row["single"], _ = per_call(lambda k: sparsecoord.kantorovich(rows[k][0], rows[k][1], cost), count, budget)

    reps = max(1, int(20000 / count) if n <= 16 else 4)
    errors = []
    for key, metric in (("batch", None), ("batch_full", False)):
        start = time.perf_counter()
        for _ in range(reps):
            batch = sparsecoord.kantorovich_batch(P, Q, cost, metric=metric)
        row[key] = (time.perf_counter() - start) / (reps * count)
        errors.append(np.abs(batch - ours).max() / np.abs(ours).max())

    if ot is not None:
        row["emd2"], _ = per_call(lambda k: ot.emd2(rows[k][0], rows[k][1], cost), count, budget)
        pot = np.array([ot.emd2(p, q, cost) for p, q in rows])
        errors.append(np.abs(pot - ours).max() / max(np.abs(pot).max(), 1e-300))
    if linprog is not None:
        lp_count = count if n <= 16 else (4 if n <= 64 else 1)
        row["linprog"], _ = per_call(lambda k: linprog_distance(rows[k][0], rows[k][1], cost), lp_count,
                                     budget if n <= 64 else 0.0)
        lp = np.array([linprog_distance(p, q, cost) for p, q in rows[:lp_count]])
        errors.append(np.abs(lp - ours[:lp_count]).max() / max(np.abs(lp).max(), 1e-300))
    row["error"] = max(errors) if errors else float("nan")
    return row


def micro(seconds: float) -> str:
    return f"{seconds * 1e6:10.2f}" if seconds == seconds else f"{'n/a':>10}"


def ratio(numerator: float, denominator: float) -> str:
    return f"{numerator / denominator:9.1f}x" if numerator == numerator else f"{'n/a':>10}"


def print_table(rows: List[dict]) -> None:
    header = (
        f"{'n':>4} {'single us':>10} {'batch us':>10} {'batch-full':>10} {'emd2 us':>10} {'linprog us':>10} "
        f"{'emd2/single':>11} {'emd2/batch':>10} {'lp/single':>10} {'max rel err':>12}"
    )
    print(header)
    print("-" * len(header))
    nan = float("nan")
    for r in rows:
        emd2, lp = r.get("emd2", nan), r.get("linprog", nan)
        print(
            f"{r['n']:>4} {micro(r['single'])} {micro(r['batch'])} {micro(r['batch_full'])} {micro(emd2)} {micro(lp)} "
            f"{ratio(emd2, r['single']):>11} {ratio(emd2, r['batch']):>10} {ratio(lp, r['single']):>10} "
            f"{r['error']:12.1e}"
        )


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", type=int, nargs="+", default=list(SIZES))
    parser.add_argument("--budget", type=float, default=0.3, help="seconds of timing per measurement")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    print(f"sparsecoord {sparsecoord.__version__}, POT {getattr(ot, '__version__', 'missing')}, "
          f"cost: Euclidean on a square grid, dense random histograms")
    print_table([measure(n, args.budget, rng) for n in args.sizes])


if __name__ == "__main__":
    main()
