"""DDL-NI's time per run against DDL's, on the paper sweep's own runs of one game.

    python benchmarks/bench_ddl_ni_vs_ddl.py [--game CMU] [--scenario stochastic] [--runs 10] [--repeats 1]

Runs run k of both learners one after the other (DDL, then DDL-NI, k = 0, 1, ...), with the
seeds, budgets (10,000 learning and 1,000 greedy episodes, 50,000-step limit) and default
preset of `sparsecoord paper`, so that both share whatever else the machine is doing. Prints
each pair's wall and CPU seconds with DDL-NI's sampling and learning phases, then the ratio of
DDL-NI's mean to DDL's, wall and CPU: the baseline is DDL measured in the same run.
"""

from __future__ import annotations

import argparse

import numpy as np

from sparsecoord.experiments.protocol import SCENARIOS
from sweep_runs import sweep_run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--game", default="CMU")
    parser.add_argument("--scenario", default="stochastic", choices=sorted(SCENARIOS))
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--repeats", type=int, default=1, help="passes over the runs")
    args = parser.parse_args()

    wall = {"ddl": [], "ddl-ni": []}
    cpu = {"ddl": [], "ddl-ni": []}
    print(f"{'run':>3} {'ddl s':>7} {'ddl-ni s':>8} {'ratio':>6} {'ddl cpu':>8} {'ddl-ni cpu':>10} "
          f"{'ni sampling':>11} {'ni learning':>11}")
    for _ in range(args.repeats):
        for run in range(args.runs):
            records = {learner: sweep_run(learner, args.game, args.scenario, run)["record"]
                       for learner in ("ddl", "ddl-ni")}
            for learner, record in records.items():
                wall[learner].append(record["wall_seconds"])
                cpu[learner].append(record["cpu_seconds"])
            seconds = records["ddl-ni"]["summary"]["seconds"]
            print(f"{run:>3} {wall['ddl'][-1]:>7.3f} {wall['ddl-ni'][-1]:>8.3f} "
                  f"{wall['ddl-ni'][-1] / wall['ddl'][-1]:>6.2f} {cpu['ddl'][-1]:>8.3f} {cpu['ddl-ni'][-1]:>10.3f} "
                  f"{seconds['sampling_seconds']:>11.3f} {seconds['learning_seconds']:>11.3f}", flush=True)
    print(f"DDL-NI / DDL on {args.game} ({args.scenario}), mean per run: wall "
          f"{np.mean(wall['ddl-ni']) / np.mean(wall['ddl']):.2f} ({np.mean(wall['ddl-ni']):.3f} s / "
          f"{np.mean(wall['ddl']):.3f} s), CPU {np.mean(cpu['ddl-ni']) / np.mean(cpu['ddl']):.2f}")


if __name__ == "__main__":
    main()
