"""The paper's Table 1 protocol for every learner, beside the paper's numbers.

    python benchmarks/bench_table1.py [--runs 10] [--games TTG,TR,HG,ISR,CIT,CMU]
                                      [--learners cq,mtga,ddl,ddl-ni,iql,jsq] [--workers 2]

Protocol (paper §4.1-4.2.2): rho 0.8, sigma -10, collisions bounce both agents back, 10,000
learning episodes then 1,000 greedy episodes, 50,000-step limit, seeds 0..runs-1; DDL, DDL-NI
and MTGA sample L = 500 episodes with tau = 0.2. Every learner runs with its defaults.

Columns, mean ± std over runs: augmented states (summed over the agents; what each learner
counts is in docs/learners.md), then per agent and greedy episode (averaged over the agents)
collisions, steps and reward, then the wall time per run. The paper's Table 1 (and, where
it has one, Table 2's runtime) follow on the same line; it has no iql/jsq rows.

Slow cells are expected: a run whose greedy agents get trapped hits the 50,000-step limit in
every episode (DDL-NI on CMU, ~50 s a run; CQ on CMU, which the paper also reports at 39,685
steps).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Dict, List, Optional, Tuple

import numpy as np

GAMES = ("TTG", "TR", "HG", "ISR", "CIT", "CMU")
LEARNERS = ("cq", "mtga", "ddl", "ddl-ni", "iql", "jsq")

# Table 1: (# state, # coll, # step, # reward), each (mean, std).
PAPER_TABLE1: Dict[str, Dict[str, Tuple[Tuple[float, float], ...]]] = {
    "TTG": {"cq": ((76.4, 10.807), (0, 0), (13.503, 0.169), (22.594, 0.771)),
            "mtga": ((218.9, 25.101), (0, 0), (15.767, 0.115), (21.719, 0.461)),
            "ddl": ((27.5, 0), (0, 0), (13.117, 0.089), (23.27, 0.518)),
            "ddl-ni": ((46.45, 3.316), (0, 0), (12.866, 0.086), (19.135, 0.654))},
    "TR": {"cq": ((137.7, 17.598), (0, 0), (15.528, 0.246), (23.188, 0.611)),
           "mtga": ((1143.2, 37.91), (0, 0), (17.080, 0.112), (22.365, 0.566)),
           "ddl": ((49.4, 1.538), (0, 0), (12.700, 0.062), (24.061, 0.585)),
           "ddl-ni": ((109.4, 9.85), (0, 0), (13.393, 0.104), (22.053, 0.571))},
    "HG": {"cq": ((108.8, 5.862), (0, 0), (14.194, 0.259), (22.937, 0.709)),
           "mtga": ((414.6, 13.802), (0, 0), (13.668, 0.126), (22.963, 0.521)),
           "ddl": ((35.3, 0.823), (0, 0), (12.051, 0.104), (23.356, 0.549)),
           "ddl-ni": ((77.3, 2.975), (0, 0), (11.981, 0.124), (23.186, 0.475))},
    "ISR": {"cq": ((99, 3.606), (0, 0), (7.683, 0.349), (23.081, 2.306)),
            "mtga": ((796.6, 134.58), (0, 0), (7.389, 0.101), (22.658, 0.691)),
            "ddl": ((52, 0), (0, 0), (6.518, 0.113), (23.212, 0.867)),
            "ddl-ni": ((62.7, 0.498), (0, 0), (6.462, 0.096), (23.445, 0.555))},
    "CIT": {"cq": ((126.8, 9.102), (0, 0), (19.997, 0.653), (21.405, 1.744)),
            "mtga": ((4203, 140.254), (0, 0), (19.249, 0.132), (19.277, 0.589)),
            "ddl": ((93, 0), (0, 0), (16.083, 0.222), (22.063, 0.575)),
            "ddl-ni": ((90, 0.642), (0, 0), (19.513, 0.147), (18.211, 0.841))},
    "CMU": {"cq": ((340.4, 32.362), (9.995, 32.4), (39685, 573.7), (-645.73, 468.1)),
            "mtga": ((16803, 84.819), (0, 0), (60.351, 0.225), (236.656, 5.995)),
            "ddl": ((181.35, 0.880), (0, 0), (39.197, 0.153), (248.615, 6.71)),
            "ddl-ni": ((296, 15.973), (0, 0), (43.732, 0.209), (245.101, 7.568))},
}
# Table 2: seconds per run (Matlab, 3.2 GHz Core i5).
PAPER_SECONDS = {
    "TTG": {"cq": 291.82, "mtga": 58.70, "ddl": 45.26, "ddl-ni": 68.71},
    "ISR": {"cq": 195.90, "mtga": 40.14, "ddl": 58.13, "ddl-ni": 54.93},
    "CMU": {"cq": 21795.21, "mtga": 513.75, "ddl": 235.79, "ddl-ni": 2206.20},
}
METRICS = ("augmented", "collisions", "steps", "reward", "seconds")


def one_run(game_name: str, learner: str, seed: int, episodes: int, eval_episodes: int) -> Dict[str, float]:
    import sparsecoord

    game = sparsecoord.make_game(game_name, rho=0.8, sigma=-10.0)
    summary = sparsecoord.train(learner, game, seed=seed, episodes=episodes, eval_episodes=eval_episodes).summary
    return {"augmented": float(np.sum(summary["augmented_states"])),
            "collisions": float(np.mean(summary["collisions"])), "steps": float(np.mean(summary["steps"])),
            "reward": float(np.mean(summary["reward"])), "seconds": float(summary["seconds"]["total"]),
            "reached": float(np.mean(summary["reached"]))}


def mean_std(values: List[float]) -> Tuple[float, float]:
    array = np.asarray(values, dtype=float)
    return float(array.mean()), float(array.std(ddof=1)) if len(array) > 1 else 0.0


def cell(stats: Optional[Tuple[float, float]], digits: int) -> str:
    if stats is None:
        return "-"
    mean, std = stats
    return f"{mean:.{digits}f} ± {std:.{digits}f}"


DIGITS = {"augmented": 1, "collisions": 3, "steps": 3, "reward": 3, "seconds": 2}


def print_table(results: Dict[Tuple[str, str], List[Dict[str, float]]], games, learners) -> None:
    widths = (5, 7, 18, 20, 22, 26, 16)
    names = ("game", "learner", "aug. states", "collisions", "steps", "reward", "s/run")
    ours = " ".join(f"{n:<{w}}" for n, w in zip(names, widths))
    print(f"{ours} | paper: {'aug. states':<17} {'coll':<15} {'steps':<16} {'reward':<18} {'s/run':>8}")
    for game in games:
        for learner in learners:
            runs = results.get((game, learner))
            if not runs:
                continue
            stats = {m: mean_std([r[m] for r in runs]) for m in METRICS}
            left = [game, learner] + [cell(stats[m], DIGITS[m]) for m in METRICS]
            paper = PAPER_TABLE1.get(game, {}).get(learner)
            seconds = PAPER_SECONDS.get(game, {}).get(learner)
            right = ([cell(paper[k], d) for k, d in zip(range(4), (1, 3, 3, 3))] if paper else ["-"] * 4)
            line = " ".join(f"{v:<{w}}" for v, w in zip(left, widths))
            widths_right = (17, 15, 16, 18)
            print(f"{line} | paper: " + " ".join(f"{v:<{w}}" for v, w in zip(right, widths_right))
                  + f" {('-' if seconds is None else f'{seconds:.2f}'):>8}")
            trapped = np.mean([r["reached"] for r in runs])
            if trapped < 1.0:
                print(f"{'':<14}(agents reached their goal in {trapped:.2%} of the greedy episodes)")


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--games", default=",".join(GAMES))
    parser.add_argument("--learners", default=",".join(LEARNERS))
    parser.add_argument("--episodes", type=int, default=10_000)
    parser.add_argument("--eval-episodes", type=int, default=1_000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", help="also write every run's numbers to this file")
    args = parser.parse_args(argv)
    games = [g.strip() for g in args.games.split(",") if g.strip()]
    learners = [name.strip().lower() for name in args.learners.split(",") if name.strip()]

    jobs = [(g, name, seed) for g in games for name in learners for seed in range(args.runs)]
    results: Dict[Tuple[str, str], List[Dict[str, float]]] = {}
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        futures = {pool.submit(one_run, g, name, seed, args.episodes, args.eval_episodes): (g, name, seed)
                   for g, name, seed in jobs}
        for done, future in enumerate(as_completed(futures), 1):
            g, name, seed = futures[future]
            run = future.result()
            results.setdefault((g, name), []).append(run)
            print(f"[{done}/{len(jobs)} {time.perf_counter() - start:7.1f} s] {g} {name} seed {seed}: "
                  f"{run['seconds']:.2f} s, steps {run['steps']:.2f}, aug {run['augmented']:.0f}",
                  file=sys.stderr, flush=True)
    print(f"Table 1 protocol: rho 0.8, sigma -10, {args.episodes} learning + {args.eval_episodes} greedy episodes, "
          f"{args.runs} runs (mean ± std); collisions, steps, reward per agent and episode")
    print_table(results, games, learners)
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({f"{g}/{name}": runs for (g, name), runs in results.items()}, handle, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
