"""The waiting question: the paper's rewards imply that its agents bump into walls
(1.4 to 13 times per episode on ISR, CIT and CMU) where ours never do. Which rule set makes
learned agents wait by pushing against walls, and does any give the paper's steps, rewards
and implied bumps together?

    python benchmarks/bench_waiting.py [--runs 10] [--games ISR,CIT,CMU] [--root-seed 0]
                                       [--workers 2] [--out docs/waiting-tables.md]

Each variant is a preset plus game rules the paper leaves open (the standing-collision rule,
the reset target) or a layout reading (TTG with each goal at the other agent's start, as
§4.1 says, against the transcription's shared goal). Protocol: the paper's §4.2.2 (rho 0.8,
sigma -10, 10,000 learning then 1,000 greedy episodes). Run r of a cell uses seed
root_seed * 1000 + r in every variant. A cell "fits" when its mean steps, reward and wall
bumps are all within 15% of the paper's (bumps: of the paper's implied bumps, or within 0.5
of them when those are below 3.3).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Sequence, Tuple

import numpy as np

from sparsecoord.experiments.protocol import TABLE1, TOLERANCE, implied_bumps

LEARNERS = ("cq", "mtga", "ddl", "ddl-ni")
GAMES = ("ISR", "CIT", "CMU")
BUMP_SLACK = 0.5  # an absolute margin for small implied bump counts


@dataclass(frozen=True)
class Variant:
    name: str
    preset: str
    game: Mapping[str, Any] = field(default_factory=dict)


VARIANTS: Tuple[Variant, ...] = (
    Variant("default", "default"),
    Variant("paper", "paper"),
    Variant("paper, standing collisions", "paper", {"standing_collisions": True}),
    Variant("paper, reset to start", "paper", {"reset": "start"}),
    Variant("paper, standing collisions, reset to start", "paper", {"standing_collisions": True, "reset": "start"}),
    Variant("default, standing collisions", "default", {"standing_collisions": True}),
)

#: TTG as §4.1 says (each agent's goal is the other's start), beside the transcription's shared goal
TTG_CROSSED = """name: TTG-crossed
provenance: TTG with each agent's goal at the other's start (the paper's §4.1 rule)
faithful: no
goal_reward: 20
collisions: anywhere
goals: swapped
thin_wall: 1,0 2,0
thin_wall: 1,1 2,1
thin_wall: 1,2 2,2
thin_wall: 1,3 2,3
thin_wall: 2,0 3,0
thin_wall: 2,1 3,1
thin_wall: 2,2 3,2
thin_wall: 2,3 3,3
map:
1....
.....
.....
.....
2....
"""


def scripted_waiting(game_name: str = "ISR", waiter: int = 1, episodes: int = 2_000,
                     seed: int = 0) -> Dict[str, float]:
    """A hand-written policy that waits by pushing against a wall: both agents walk their
    shortest paths; when they would meet (head-on, or entering one cell), agent ``waiter``
    (0-based) bumps a wall beside it instead, so the other enters its cell (a mover may share
    the cell of an agent that stays: standing collisions off) and both then go on. Means per
    agent over ``episodes`` episodes at rho 0.8, sigma -10."""
    import sparsecoord

    game = sparsecoord.make_game(game_name, rho=0.8, sigma=-10.0)
    neighbour, distance, goals = np.asarray(game.layout.neighbour), game.distances(), game.goals
    totals = {k: np.zeros(game.n_agents) for k in ("steps", "reward", "bumps", "collisions")}
    for episode_seed in np.random.SeedSequence(seed).generate_state(episodes):
        states = game.reset(seed=int(episode_seed))
        while True:
            absorbed = game.absorbed
            actions = [0 if absorbed[i] else min((a for a in range(4) if neighbour[states[i]][a] >= 0),
                                                 key=lambda a: distance[neighbour[states[i]][a], goals[i]])
                       for i in range(2)]
            ahead = [states[i] if absorbed[i] else neighbour[states[i]][actions[i]] for i in range(2)]
            other = 1 - waiter
            meeting = (ahead[waiter] == states[other] and ahead[other] == states[waiter]) or ahead[0] == ahead[1]
            walls = [a for a in range(4) if neighbour[states[waiter]][a] < 0]
            if meeting and not any(absorbed) and walls:
                actions[waiter] = walls[0]
            result = game.step(actions)
            for i in range(2):
                if not absorbed[i]:
                    totals["steps"][i] += 1
                    totals["reward"][i] += result.rewards[i]
                    totals["bumps"][i] += neighbour[states[i]][actions[i]] < 0
                    totals["collisions"][i] += result.collisions[i]
            states = result.states
            if result.done or result.truncated:
                break
    return {k: float(v.mean() / episodes) for k, v in totals.items()}


def one_run(variant: Variant, game_name: str, learner: str, seed: int, episodes: int,
            eval_episodes: int) -> Dict[str, float]:
    import sparsecoord

    game = sparsecoord.make_game(game_name, rho=0.8, sigma=-10.0, preset=variant.preset, **variant.game)
    result = sparsecoord.train(learner, game, seed=seed, episodes=episodes, eval_episodes=eval_episodes,
                               preset=variant.preset)
    s = result.summary
    return {"steps": float(np.mean(s["steps"])), "reward": float(np.mean(s["reward"])),
            "bumps": float(np.mean(s["bumps"])), "collisions": float(np.mean(s["collisions"])),
            "reached": float(min(s["reached"]))}


def fits(game: str, learner: str, cell: Mapping[str, float]) -> bool:
    if game not in TABLE1:
        return False
    paper = TABLE1[game][learner]
    bumps = implied_bumps(game, learner).mean
    close = [abs(cell[m] / paper[m].mean - 1) <= TOLERANCE for m in ("steps", "reward")]
    close.append(abs(cell["bumps"] - bumps) <= max(TOLERANCE * abs(bumps), BUMP_SLACK))
    return all(close)


def markdown(results: Mapping[Tuple[str, str, str], Dict[str, float]], games: Sequence[str], runs: int) -> str:
    lines = []
    for variant in VARIANTS:
        lines += [f"### {variant.name}", "",
                  "| game | learner | steps (paper) | reward (paper) | wall bumps (paper's implied) | collisions | "
                  "reached, worst run | fits |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for game in games:
            for learner in LEARNERS:
                cell = results.get((variant.name, game, learner))
                if cell is None:
                    continue
                if game in TABLE1:
                    paper = TABLE1[game][learner]
                    ref = (f" ({paper['steps'].mean:g})", f" ({paper['reward'].mean:g})",
                           f" ({implied_bumps(game, learner).mean:.2f})")
                else:
                    ref = ("", "", "")
                lines.append(f"| {game} | {learner} | {cell['steps']:.2f}{ref[0]} | {cell['reward']:.2f}{ref[1]} | "
                             f"{cell['bumps']:.2f}{ref[2]} | {cell['collisions']:.3f} | {cell['reached']:.3f} | "
                             f"{'yes' if fits(game, learner, cell) else 'no'} |")
        lines.append("")
    counts = {v.name: sum(fits(g, l, results[(v.name, g, l)]) for g in games for l in LEARNERS
                          if (v.name, g, l) in results) for v in VARIANTS}
    summary = ["| variant | cells that fit steps, reward and implied bumps together |", "| --- | --- |"]
    summary += [f"| {name} | {count} of {sum(1 for g in games if g in TABLE1) * len(LEARNERS)} |"
                for name, count in counts.items()]
    return "\n".join(summary + ["", f"Means over {runs} runs per cell.", ""] + lines)


def main(argv: Sequence[str] = ()) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--games", default=",".join(GAMES) + ",TTG,TTG-crossed")
    parser.add_argument("--episodes", type=int, default=10_000)
    parser.add_argument("--eval-episodes", type=int, default=1_000)
    parser.add_argument("--root-seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default=None, help="write the tables (Markdown) here")
    args = parser.parse_args(list(argv) or None)
    games = [g.strip() for g in args.games.split(",") if g.strip()]
    with tempfile.TemporaryDirectory() as tmp:
        crossed = Path(tmp) / "ttg-crossed.txt"
        crossed.write_text(TTG_CROSSED)
        source = {g: (str(crossed) if g == "TTG-crossed" else g) for g in games}
        jobs = [(v, g, learner, args.root_seed * 1000 + r) for v in VARIANTS for g in games for learner in LEARNERS
                for r in range(args.runs)]
        start = time.perf_counter()
        per_run: Dict[Tuple[str, str, str], List[Dict[str, float]]] = {}
        with ProcessPoolExecutor(args.workers) as pool:
            futures = {pool.submit(one_run, v, source[g], learner, seed, args.episodes, args.eval_episodes):
                       (v.name, g, learner) for v, g, learner, seed in jobs}
            for future, key in futures.items():
                per_run.setdefault(key, []).append(future.result())
    results = {key: {m: float(np.mean([r[m] for r in runs])) if m != "reached" else min(r[m] for r in runs)
                     for m in runs[0]} for key, runs in per_run.items()}
    seconds = time.perf_counter() - start
    waiting = scripted_waiting()
    scripted = (f"A scripted policy on ISR in which agent 2 waits by pushing against a wall while agent 1 "
                f"passes (`scripted_waiting`, 2,000 episodes): {waiting['steps']:.3f} steps, reward "
                f"{waiting['reward']:.3f}, {waiting['bumps']:.3f} wall bumps and {waiting['collisions']:.3f} "
                f"collisions per agent and episode (the paper's DDL: 6.518 steps, 23.212 reward, no collision).\n\n")
    text = (f"Waiting study: {len(jobs)} runs in {seconds:.0f} s (root seed {args.root_seed}; "
            f"`python benchmarks/bench_waiting.py --runs {args.runs}`).\n\n" + scripted
            + markdown(results, games, args.runs))
    if args.out:
        Path(args.out).write_text(text)
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
