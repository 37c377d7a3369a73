"""What accounting a greedy livelock saves (docs/learners.md, "Livelocks are accounted, not
played"): the same greedy episodes of a livelocked policy evaluated in the core
(`Policy.evaluate`: the cycle's remaining laps accounted) and played step by step (the replay
path, which records every step and never accounts), alternated in one run.

    python benchmarks/bench_cycle.py [--learner cq] [--game TTG] [--episodes 50] [--repeats 3]

The policy is learned without a collision penalty at rho 1 (the paper's Figure 4), where CQ's
and MTGA's greedy agents bounce off each other until the 50,000-step limit. Prints each
path's seconds per episode (the range over the repeats) and the ratio of the medians; the
two paths' records are checked to be identical first.
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Callable, List

import numpy as np

import sparsecoord
from sparsecoord.results import episode_table

FIELDS = ("length", "steps", "reward", "collisions", "bumps", "failed_moves", "reached")


def seconds(call: Callable[[], object]) -> float:
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--learner", default="cq")
    parser.add_argument("--game", default="TTG")
    parser.add_argument("--episodes", type=int, default=50, help="greedy episodes per measurement")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=5)
    args = parser.parse_args()

    game = sparsecoord.make_game(args.game, rho=1.0, sigma=0.0)
    policy = sparsecoord.train(args.learner, game, seed=args.seed, episodes=1000, eval_episodes=1).policy
    accounted = policy.evaluate(game, episodes=args.episodes)
    played = episode_table(policy._play(game, None, args.episodes, record=True)["records"])
    if not all(np.array_equal(accounted[f], played[f]) for f in FIELDS):
        raise SystemExit("the accounted records differ from the played ones")
    capped = int((accounted["length"] == game.options["max_steps"]).sum())
    print(f"{args.learner} on {args.game} (rho 1, sigma 0), seed {args.seed}: {capped} of {args.episodes} greedy "
          f"episodes run to the {game.options['max_steps']:,}-step limit; records identical")

    times = {"accounted": [], "played": []}  # type: dict[str, List[float]]
    for _ in range(args.repeats):
        times["accounted"].append(seconds(lambda: policy.evaluate(game, episodes=args.episodes)))
        times["played"].append(seconds(lambda: policy._play(game, None, args.episodes, record=True)))
    print("| path | seconds per episode (min - max) |\n| --- | --- |")
    for name, values in times.items():
        per = [v / args.episodes for v in values]
        print(f"| {name} | {min(per):.2e} - {max(per):.2e} |")
    ratio = statistics.median(times["played"]) / statistics.median(times["accounted"])
    print(f"\nplayed / accounted (medians of {args.repeats}, alternated): {ratio:,.0f}x")


if __name__ == "__main__":
    main()
