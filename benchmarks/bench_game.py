"""Engine speed: steps per second of random episodes in C++ and through the Python API.

    python benchmarks/bench_game.py [--games TTG,ISR,CMU,NTU] [--seconds 1]

Reports game steps and agent-steps per second of `Game.random_rollouts` (the C++ loop) and
of a Python loop over `Game.step`, and their ratio, measured in the same run.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import sparsecoord
from rollout_rate import rollout_rates


def python_rate(game, seconds: float) -> float:
    rng = np.random.default_rng(0)
    game.reset(0)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        result = game.step(rng.integers(0, 4, size=game.n_agents))
        steps += 1
        if result.done or result.truncated:
            game.reset(steps)
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--games", default="TTG,ISR,CMU,NJU,NTU")
    parser.add_argument("--seconds", type=float, default=1.0)
    args = parser.parse_args()
    print(f"{'game':<6} {'C++ steps/s':>14} {'C++ agent-steps/s':>18} {'Python steps/s':>15} {'ratio':>7}")
    for name in args.games.split(","):
        game = sparsecoord.make_game(name, rho=0.8, sigma=-10.0, max_steps=50_000)
        steps, agent_steps = rollout_rates(game, args.seconds)
        py = python_rate(game, args.seconds)
        print(f"{name:<6} {steps:>14,.0f} {agent_steps:>18,.0f} {py:>15,.0f} {steps / py:>6.0f}x")


if __name__ == "__main__":
    main()
