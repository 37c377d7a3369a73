"""The fidelity study (issue 9): every choice the paper leaves open, one at a time, against the
paper's Table 1 on ISR, CIT and CMU.

    python benchmarks/bench_fidelity.py [--runs 10] [--games ISR,CIT,CMU] [--variants all]
                                        [--root-seed 0] [--workers 2] [--out docs/fidelity-tables.md]

Protocol: the paper's §4.2.2 (rho 0.8, sigma -10, 10,000 learning then 1,000 greedy episodes,
50,000-step limit), with the library's defaults except for the one choice a variant changes.
Seeds: run r of a cell uses seed root_seed * 1000 + r, the same for every variant, so the
variants differ by their choice only. Each cell gives the mean over runs of the per-agent
means (steps, reward, collisions), the augmented states (summed over agents, and per agent),
the smallest per-run fraction of greedy episodes in which every agent reached its goal, and
for steps and reward the deviation from the paper's value. A variant that does not concern a
learner (e.g. tau for CQ) is not run for it.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from sparsecoord.experiments.protocol import TABLE1, TOLERANCE, implied_bumps

LEARNERS = ("cq", "mtga", "ddl", "ddl-ni")
GAMES = ("ISR", "CIT", "CMU")


@dataclass(frozen=True)
class Variant:
    name: str
    why: str
    game: Mapping[str, Any] = field(default_factory=dict)
    params: Mapping[str, Any] = field(default_factory=dict)  # applied where the learner declares them
    learners: Tuple[str, ...] = LEARNERS
    preset: str = "default"  # what the parameters and game rules not named here start from


VARIANTS: Tuple[Variant, ...] = (
    Variant("defaults", "the library's defaults"),
    Variant("paper", "every rule as the paper writes it (the paper preset: Algorithm 1 once, zero-initialised "
            "entries, rule (7) from the augmented entry, no coordination from collisions, the last episode's "
            "values, MTGA's tau 0.2)", preset="paper"),
    Variant("reward_model=arrival", "goal reward paid on arrival only, wall bumps only when the move succeeds",
            game={"reward_model": "arrival"}),
    Variant("reward_noise=1", "every reward gets normal noise of spread 1 (the paper's \"expected\" rewards; "
            "CQ-learning's original experiments)", game={"reward_noise": 1.0}),
    Variant("standing_collisions=True", "moving into an agent that stays is a collision",
            game={"standing_collisions": True}),
    Variant("swap_collisions=False", "agents that swap cells pass each other", game={"swap_collisions": False}),
    Variant("reset=start", "a colliding agent goes back to its start", game={"reset": "start"}),
    Variant("augmented_init=local", "new augmented entries copy the local Q (DDL's, DDL-NI's and CQ-learning's "
            "default)", params={"augmented_init": "local"}, learners=("mtga",)),
    Variant("augmented_init=zero", "new augmented entries start at 0 (Algorithm 2, line 16; MTGA's default)",
            params={"augmented_init": "zero"}, learners=("cq", "ddl", "ddl-ni")),
    Variant("average_last=0", "the evaluated policy acts on the values the last learning episode left (the paper), "
            "not on their average over the last 10% of episodes", params={"average_last": 0.0}),
    Variant("unvisited=zero", "greedy play in a coordinated state learning never entered acts on all-zero values",
            params={"unvisited": "zero"}),
    Variant("tau=0.2", "MTGA with the paper's threshold, 0.2 x the largest similarity (DDL's default)",
            params={"tau": 0.2}, learners=("mtga",)),
    Variant("tau=0.1", "a lower threshold", params={"tau": 0.1}, learners=("mtga", "ddl", "ddl-ni")),
    Variant("tau=0.05", "a much lower threshold for DDL and DDL-NI (MTGA's default)", params={"tau": 0.05},
            learners=("ddl", "ddl-ni")),
    Variant("threshold_scope=global", "tau x the largest degree of all agents",
            params={"threshold_scope": "global"}, learners=("ddl", "ddl-ni")),
    Variant("reidentify_every=0", "Algorithm 1 once, before learning, as the paper (no continued identification)",
            params={"reidentify_every": 0}, learners=("ddl", "ddl-ni")),
    Variant("coordinate_collisions=False", "only Algorithm 1 coordinates (the paper)",
            params={"coordinate_collisions": False}, learners=("ddl", "ddl-ni")),
    Variant("local_target=augmented", "rule (7) as the paper: acting alone into a coordinated state "
            "bootstraps from its augmented entry (DDL-NI's default)", params={"local_target": "augmented"},
            learners=("ddl",)),
    Variant("local_target=local", "acting alone always bootstraps from the local Q (DDL's default)",
            params={"local_target": "local"}, learners=("ddl-ni",)),
    Variant("paper_rules", "DDL with the paper's rule (7) and Algorithm 1 alone (its defaults until December "
            "2026)", params={"local_target": "augmented", "coordinate_collisions": False},
            learners=("ddl",)),
    Variant("paper_rules_ddl_ni", "DDL-NI with Algorithm 1 alone and zero new entries (its defaults until "
            "December 2026)", params={"coordinate_collisions": False, "augmented_init": "zero"},
            learners=("ddl-ni",)),
    Variant("min_samples=3", "an action counts in eq. (4) after 3 samples under a group",
            params={"min_samples": 3}, learners=("ddl", "ddl-ni")),
    Variant("variance_floor=none", "CQ's t-test on the sample variance alone (constant windows: t = +-inf)",
            params={"variance_floor": "none"}, learners=("cq",)),
    Variant("bootstrap=next_state", "CQ bootstraps from the next augmented entry",
            params={"bootstrap": "next_state"}, learners=("cq",)),
    Variant("joint_sampling=after_detection", "CQ feeds joint windows at every visit after a rejection",
            params={"joint_sampling": "after_detection"}, learners=("cq",)),
    Variant("reward_noise=1,joint_sampling=after_detection", "CQ with noisy rewards and joint windows fed at "
            "every visit after a rejection: the most augmented states of any CQ reading",
            game={"reward_noise": 1.0}, params={"joint_sampling": "after_detection"}, learners=("cq",)),
    Variant("standing_collisions=True,reward_noise=1,bootstrap=next_state,joint_sampling=after_detection",
            "the game closest to the paper's CQ on ISR and CIT (the public benchmarks' strict collision rule, noisy rewards), with "
            "CQ bootstrapping from the next augmented entry and feeding joint windows at every visit after a "
            "rejection; every learner in the same game",
            game={"standing_collisions": True, "reward_noise": 1.0},
            params={"bootstrap": "next_state", "joint_sampling": "after_detection"}),
)


def one_run(variant: Variant, game_name: str, learner: str, seed: int, episodes: int,
            eval_episodes: int) -> Dict[str, Any]:
    import sparsecoord

    declared = {p.name for p in sparsecoord.registry().learners[learner].learner.parameters}
    params = {k: v for k, v in variant.params.items() if k in declared}
    game = sparsecoord.make_game(game_name, rho=0.8, sigma=-10.0, preset=variant.preset, **variant.game)
    start = time.perf_counter()
    run = sparsecoord.train(learner, game, seed=seed, episodes=episodes, eval_episodes=eval_episodes,
                            preset=variant.preset, **params)
    s = run.summary
    every_agent = run.evaluation["reached"].all(axis=1).mean() if len(run.evaluation["length"]) else 0.0
    return {"steps": float(np.mean(s["steps"])), "reward": float(np.mean(s["reward"])),
            "bumps": float(np.mean(s["bumps"])),
            "collisions": float(np.mean(s["collisions"])), "states_total": float(s["augmented_states_total"]),
            "states_per_agent": float(s["augmented_states_mean"]), "reached": float(every_agent),
            "seconds": time.perf_counter() - start}


def applies(variant: Variant, learner: str) -> bool:
    return learner in variant.learners


def summarise(runs: Sequence[Mapping[str, float]]) -> Dict[str, float]:
    out = {k: float(np.mean([r[k] for r in runs])) for k in runs[0]}
    out.update({f"{k}_std": float(np.std([r[k] for r in runs], ddof=1)) if len(runs) > 1 else 0.0
                for k in ("steps", "reward")})
    out["reached_min"] = float(min(r["reached"] for r in runs))
    return out


def deviation(ours: float, paper: float) -> float:
    return (ours - paper) / abs(paper)


def paper_values(game: str, learner: str) -> Optional[Dict[str, float]]:
    row = TABLE1.get(game, {}).get(learner)
    if row is None:
        return None
    return {"states": row["augmented_states"].mean, "collisions": row["collisions"].mean,
            "steps": row["steps"].mean, "reward": row["reward"].mean}


def within(cell: Mapping[str, float], paper: Mapping[str, float]) -> bool:
    return (abs(deviation(cell["steps"], paper["steps"])) <= TOLERANCE
            and abs(deviation(cell["reward"], paper["reward"])) <= TOLERANCE)


def markdown(results: Mapping[Tuple[str, str, str], Dict[str, float]], variants: Sequence[Variant],
             games: Sequence[str], runs: int) -> str:
    lines = []
    for variant in variants:
        lines += [f"### {variant.name}", "", f"{variant.why}.", "",
                  "| game | learner | steps (paper) | Δ steps | reward (paper) | Δ reward | "
                  "wall bumps (paper's implied) | collisions | states: total / per agent (paper) | "
                  "reached (min run) | s/run |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        inside = total = 0
        for game in games:
            for learner in LEARNERS:
                cell = results.get((variant.name, game, learner))
                if cell is None:
                    continue
                paper = paper_values(game, learner)
                total += 1
                mark = ""
                if paper is not None and within(cell, paper):
                    inside += 1
                    mark = " ✓"
                lines.append(
                    f"| {game} | {learner}{mark} | {cell['steps']:.2f} ± {cell['steps_std']:.2f} ({paper['steps']:g}) | "
                    f"{deviation(cell['steps'], paper['steps']):+.0%} | {cell['reward']:.2f} ± {cell['reward_std']:.2f} "
                    f"({paper['reward']:g}) | {deviation(cell['reward'], paper['reward']):+.0%} | "
                    f"{cell['bumps']:.2f} ({implied_bumps(game, learner).mean:.2f}) | "
                    f"{cell['collisions']:.3f} ({paper['collisions']:g}) | {cell['states_total']:.1f} / "
                    f"{cell['states_per_agent']:.1f} ({paper['states']:g}) | {cell['reached_min']:.3f} | "
                    f"{cell['seconds']:.2f} |")
        lines += ["", f"{inside} of {total} cells within {TOLERANCE:.0%} of the paper's steps and reward "
                  f"(✓), {runs} runs each.", ""]
    return "\n".join(lines)


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--games", default=",".join(GAMES))
    parser.add_argument("--variants", default="all", help="comma-separated variant names, or all")
    parser.add_argument("--root-seed", type=int, default=0)
    parser.add_argument("--episodes", type=int, default=10_000)
    parser.add_argument("--eval-episodes", type=int, default=1_000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", help="write the Markdown tables here (else stdout)")
    parser.add_argument("--json", help="also write every cell's numbers to this file")
    args = parser.parse_args(argv)
    games = [g.strip().upper() for g in args.games.split(",") if g.strip()]
    known = {v.name: v for v in VARIANTS}
    wanted = list(known) if args.variants == "all" else [n.strip() for n in args.variants.split(",")]
    unknown = [n for n in wanted if n not in known]
    if unknown:
        parser.error(f"unknown variant(s) {', '.join(unknown)}; known: {', '.join(known)}")
    variants = [known[n] for n in wanted]
    jobs = [(v, g, learner, args.root_seed * 1000 + r) for v in variants for g in games for learner in LEARNERS
            if applies(v, learner) for r in range(args.runs)]
    start = time.perf_counter()
    collected: Dict[Tuple[str, str, str], List[Dict[str, float]]] = {}
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        futures = [pool.submit(one_run, v, g, learner, seed, args.episodes, args.eval_episodes)
                   for v, g, learner, seed in jobs]
        for done, ((v, g, learner, seed), future) in enumerate(zip(jobs, futures), 1):
            collected.setdefault((v.name, g, learner), []).append(future.result())
            if done % 20 == 0 or done == len(jobs):
                print(f"[{done}/{len(jobs)} {time.perf_counter() - start:6.1f} s]", file=sys.stderr, flush=True)
    results = {key: summarise(runs) for key, runs in collected.items()}
    wall = time.perf_counter() - start
    text = (f"Fidelity study: {len(jobs)} runs in {wall:.0f} s with {args.workers} workers "
            f"(root seed {args.root_seed}).\n\n" + markdown(results, variants, games, args.runs))
    if args.out:
        Path(args.out).write_text(text)
    else:
        print(text)
    if args.json:
        Path(args.json).write_text(json.dumps({"/".join(k): v for k, v in results.items()}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
