"""Wall time of full paper-protocol runs of DDL and DDL-NI, beside the paper's Table 2.

    python benchmarks/bench_ddl.py [--games TTG,ISR,CIT,CMU,NJU,NTU] [--runs 3] [--learners ddl,ddl-ni]

Protocol (paper §4.1): rho 0.8, sigma -10, L = 500 sampling episodes, 10,000 learning
episodes, 1,000 greedy evaluation episodes, 50,000-step limit. Prints, per game and learner,
the mean wall time per run (and per phase), the paper's runtime (Matlab on a 3.2 GHz Core
i5), the learning loop's agent-steps per second, and its ratio to the bare engine's
agent-steps per second (random actions, same game, measured in the same run), plus steps to
goal and augmented states next to the paper's Table 1.
"""

from __future__ import annotations

import argparse

import numpy as np

import sparsecoord
from sparsecoord.experiments.protocol import TABLE1, TABLE2_SECONDS
from rollout_rate import rollout_rates

def fmt(value, spec=".2f", missing="-"):
    return missing if value is None else format(value, spec)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--games", default="TTG,ISR,CIT,CMU,NJU,NTU")
    parser.add_argument("--learners", default="ddl,ddl-ni")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--episodes", type=int, default=10_000)
    parser.add_argument("--eval-episodes", type=int, default=1_000)
    args = parser.parse_args()

    header = (f"{'game':<5} {'learner':<7} {'s/run':>8} {'sample':>7} {'learn':>7} {'eval':>7} {'paper s':>8} "
              f"{'learn agent-steps/s':>20} {'vs engine':>9} {'steps':>8} {'paper':>7} {'aug':>7} {'paper':>7}")
    print(header)
    for name in args.games.split(","):
        game = sparsecoord.make_game(name, rho=0.8, sigma=-10.0)
        engine_rate = rollout_rates(game, 0.5)[1]
        for learner in args.learners.split(","):
            totals, phases, rates, steps, augmented = [], [], [], [], []
            for run in range(args.runs):
                result = sparsecoord.train(learner, game, seed=run, episodes=args.episodes,
                                           eval_episodes=args.eval_episodes)
                s = result.summary
                totals.append(s["seconds"]["total"])
                phases.append([s["seconds"].get(k, 0.0) for k in ("sampling_seconds", "learning_seconds",
                                                                   "evaluation_seconds")])
                rates.append(s["learning_agent_steps_per_second"])
                steps.append(np.mean(s["steps"]))
                augmented.append(np.sum(s["augmented_states"]))
            sample_s, learn_s, eval_s = np.mean(phases, axis=0)
            rate = float(np.mean(rates))
            paper = TABLE1.get(name, {}).get(learner)
            paper_aug, paper_steps = (paper["augmented_states"].mean, paper["steps"].mean) if paper else (None, None)
            print(f"{name:<5} {learner:<7} {np.mean(totals):>8.3f} {sample_s:>7.3f} {learn_s:>7.3f} {eval_s:>7.3f} "
                  f"{fmt(TABLE2_SECONDS.get(name, {}).get(learner)):>8} {rate:>20,.0f} {rate / engine_rate:>8.2f}x "
                  f"{np.mean(steps):>8.2f} {fmt(paper_steps, '.3f'):>7} {np.mean(augmented):>7.1f} "
                  f"{fmt(paper_aug, '.1f'):>7}")


if __name__ == "__main__":
    main()
