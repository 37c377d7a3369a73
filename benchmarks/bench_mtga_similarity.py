"""MTGA's identification: the similarities over the pairs with a changed state (what
identify_mtga runs) against the two full S x S tables of state distances (the definition,
_core.mtga_dense_similarity), measured in the same run, interleaved.

    python benchmarks/bench_mtga_similarity.py [--games rooms-30x30-a4-s0,CMU] [--repeats 3] [--rho 0.8]

Prints per game the states, the changed states per agent, and for each form the range of
process CPU seconds (sampling included in both) with their ratio; checks that the two
agree bit for bit.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import sparsecoord
from sparsecoord import _core
from sparsecoord.params import resolve
from sparsecoord_learners.mtga import PARAMETERS, mtga_config


def cpu_seconds(function):
    started = time.process_time()
    value = function()
    return time.process_time() - started, value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--games", default="rooms-30x30-a4-s0,CMU")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--rho", type=float, default=0.8)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    config = mtga_config(resolve("mtga", PARAMETERS, {}))
    print(f"{'game':<22} {'states':>7} {'changed':>18} {'changed pairs s':>16} {'full tables s':>14} {'ratio':>6}")
    for name in args.games.split(","):
        game = sparsecoord.make_game(name, rho=args.rho)
        fast, dense = [], []
        for _ in range(args.repeats):
            seconds, identified = cpu_seconds(lambda: _core.identify_mtga(game.core, config, args.seed))
            fast.append(seconds)
            seconds, reference = cpu_seconds(lambda: _core.mtga_dense_similarity(game.core, config, args.seed))
            dense.append(seconds)
            if not np.array_equal(identified["similarity"], reference):
                raise SystemExit(f"{name}: the two forms disagree")
        changed = identified["changed_states"]
        print(f"{name:<22} {game.n_states[0]:>7} {min(changed):>8}-{max(changed):<9} "
              f"{min(fast):>7.2f}-{max(fast):<8.2f} {min(dense):>6.2f}-{max(dense):<7.2f} "
              f"{np.median(dense) / np.median(fast):>6.1f}")


if __name__ == "__main__":
    main()
