"""The bare engine's speed, the baseline several benchmarks report ratios against."""

from __future__ import annotations

import time

import sparsecoord


def rollout_rates(game: sparsecoord.Game, seconds: float) -> "tuple[float, float]":
    """(game steps/s, agent-steps/s) of `Game.random_rollouts` (the C++ loop), doubling the
    number of episodes per call until ``seconds`` have been measured."""
    episodes, steps, agent_steps, elapsed = 1, 0, 0, 0.0
    while elapsed < seconds:
        start = time.perf_counter()
        stats = game.random_rollouts(episodes, seed=episodes)
        elapsed += time.perf_counter() - start
        steps += stats["steps"]
        agent_steps += stats["agent_steps"]
        episodes *= 2
    return steps / elapsed, agent_steps / elapsed
