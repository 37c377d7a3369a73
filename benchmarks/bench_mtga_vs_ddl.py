"""MTGA's time per run against DDL's on the paper sweep's own runs, with MTGA's joint entries
starting at 0 (the paper's Algorithm 2, line 16) and at the agent's own Q.

    python benchmarks/bench_mtga_vs_ddl.py [--game CMU] [--scenario stochastic] [--runs 10]
                                           [--presets default,paper]

Runs run k of DDL, MTGA and MTGA with ``augmented_init=local`` one after the other (k = 0, 1,
...), with the seeds, budgets (10,000 learning and 1,000 greedy episodes, 50,000-step limit)
and presets of `sparsecoord paper`, so that all three share whatever else the machine is
doing. Prints, per preset and learner, each run's CPU time (its record's) and its ratio to DDL's (the
baseline, measured in the same run), the learning agent-steps (exact, from the learning
curves) and the greedy steps per agent.
"""

from __future__ import annotations

import argparse
from typing import Dict, List, Tuple

import numpy as np

from sparsecoord.experiments.protocol import SCENARIOS
from sweep_runs import sweep_run

VARIANTS: Tuple[Tuple[str, str, Tuple[Tuple[str, str], ...]], ...] = (
    ("ddl", "ddl", ()),
    ("mtga (zero, the paper's)", "mtga", ()),
    ("mtga, augmented_init=local", "mtga", (("augmented_init", "local"),)),
)


def one_run(learner: str, overrides: Tuple[Tuple[str, str], ...], preset: str, game: str, scenario: str,
            run: int) -> Tuple[float, float, float]:
    """(CPU seconds of the run, learning agent-steps, greedy steps per agent) of one run."""
    result = sweep_run(learner, game, scenario, run, preset, overrides)
    record = result["record"]
    learning_steps = float(np.asarray(result["curves"]["steps"]).sum())
    return record["cpu_seconds"], learning_steps, float(np.mean(record["summary"]["steps"]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--game", default="CMU")
    parser.add_argument("--scenario", default="stochastic", choices=sorted(SCENARIOS))
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--presets", default="default,paper")
    args = parser.parse_args()
    if args.runs < 1:
        parser.error(f"--runs must be an integer >= 1, got {args.runs}")

    print("| preset | learner | CPU per run | / DDL | learning agent-steps (min-max) | greedy steps |")
    print("| --- | --- | --- | --- | --- | --- |")
    for preset in args.presets.split(","):
        rows: Dict[str, List[Tuple[float, float, float]]] = {name: [] for name, _, _ in VARIANTS}
        for run in range(args.runs):
            for name, learner, overrides in VARIANTS:
                rows[name].append(one_run(learner, overrides, preset, args.game, args.scenario, run))
        baseline = np.mean([cpu for cpu, _, _ in rows["ddl"]])
        for name, values in rows.items():
            cpu, steps, greedy = (np.array(column) for column in zip(*values))
            print(f"| {preset} | {name} | {cpu.mean():.3f} s | {cpu.mean() / baseline:.2f}x | "
                  f"{steps.mean() / 1e6:.2f} M ({steps.min() / 1e6:.2f}-{steps.max() / 1e6:.2f}) | {greedy.mean():.2f} |")


if __name__ == "__main__":
    main()
