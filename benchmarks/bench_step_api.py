"""Step APIs against each other: `Game.step` in a Python loop, `VectorGame.step` at several
numbers of environments, and the core's own loop (`Game.random_rollouts`), in one run.

    python benchmarks/bench_step_api.py [--game TTG] [--rho 0.8] [--envs 1,16,256,4096] [--seconds 1]

Prints a Markdown table of environment steps per second (one step of one environment, all
its agents) and the ratio to `Game.step`. Actions are drawn in advance for the Python APIs,
so their figures are the cost of stepping alone; the core draws its own.
"""

from __future__ import annotations

import argparse
import time
from typing import Callable, List, Tuple

import numpy as np

import sparsecoord
from rollout_rate import rollout_rates

BLOCK = 64  # pre-drawn action sets cycled through


def rate(step: Callable[[int], int], seconds: float) -> float:
    """Environment steps per second of calling ``step(k)`` (which returns how many it did)."""
    steps, calls, start = 0, 0, time.perf_counter()
    while True:
        for _ in range(16):
            steps += step(calls % BLOCK)
            calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return steps / elapsed


def game_step_rate(game: sparsecoord.Game, seconds: float) -> float:
    actions = np.random.default_rng(0).integers(0, 4, size=(BLOCK, game.n_agents))
    game.reset(0)

    def step(k: int) -> int:
        result = game.step(actions[k])
        if result.done or result.truncated:
            game.reset(k)
        return 1

    return rate(step, seconds)


def vector_rate(game: sparsecoord.Game, n_envs: int, seconds: float) -> float:
    envs = sparsecoord.VectorGame(game, n_envs)
    envs.reset(0)
    actions = np.random.default_rng(0).integers(0, 4, size=(BLOCK, n_envs, game.n_agents))

    def step(k: int) -> int:
        envs.step(actions[k])
        return n_envs

    return rate(step, seconds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--game", default="TTG")
    parser.add_argument("--rho", type=float, default=0.8)
    parser.add_argument("--envs", default="1,16,256,4096", help="numbers of environments, comma-separated")
    parser.add_argument("--seconds", type=float, default=1.0, help="measuring time per row")
    args = parser.parse_args()
    game = sparsecoord.make_game(args.game, rho=args.rho, sigma=-10.0)
    base = game_step_rate(game, args.seconds)
    rows: List[Tuple[str, str, float]] = [("`Game.step` (Python loop)", "1", base)]
    for n_envs in (int(n) for n in args.envs.split(",")):
        rows.append(("`VectorGame.step`", f"{n_envs:,}", vector_rate(game, n_envs, args.seconds)))
    rows.append(("`Game.random_rollouts` (C++ loop)", "1", rollout_rates(game, args.seconds)[0]))
    print(f"{args.game}, rho {args.rho}: environment steps per second\n")
    print("| API | envs | steps/s | x `Game.step` |")
    print("|---|---:|---:|---:|")
    for api, envs, steps in rows:
        print(f"| {api} | {envs} | {steps:,.0f} | {steps / base:,.1f} |")
    best = max(steps for api, _, steps in rows if api == "`VectorGame.step`")
    print(f"\nbest VectorGame.step: {best / base:.0f}x Game.step (target: at least 20x)")


if __name__ == "__main__":
    main()
