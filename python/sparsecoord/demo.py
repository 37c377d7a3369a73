"""The built-in demo until learners are chosen: draw a game and play random episodes."""

from __future__ import annotations

from typing import Callable, List

import numpy as np

from sparsecoord.game import Game, check_int, check_seed
from sparsecoord.render import render

#: the most episodes a demo plays (it prints a line for each)
MAX_DEMO_EPISODES = 100_000


def random_episodes(game: Game, episodes: int, seed: int, echo: Callable[[str], None] = print) -> List[dict]:
    """Plays ``episodes`` episodes with uniform random actions; prints and returns a line each.

    The game's draws and the actions come from two streams of one SeedSequence(seed).
    """
    episodes = check_int("episodes", episodes, minimum=1, maximum=MAX_DEMO_EPISODES)
    game_stream, action_stream = np.random.SeedSequence(check_seed(seed)).spawn(2)
    actions_rng = np.random.default_rng(action_stream)
    game_seeds = game_stream.generate_state(episodes, dtype=np.uint64)
    records = []
    for e in range(episodes):
        game.reset(int(game_seeds[e]))
        total = np.zeros(game.n_agents)
        collisions = np.zeros(game.n_agents, dtype=int)
        result = None
        while result is None or not (result.done or result.truncated):
            result = game.step(actions_rng.integers(0, 4, size=game.n_agents))
            total += result.rewards
            collisions += result.collisions
        record = {"episode": e, "steps": game.steps, "rewards": total.tolist(),
                  "collisions": collisions.tolist(), "all_at_goal": bool(result.done)}
        echo(f"episode {e + 1}: steps {game.steps}, rewards {np.round(total, 2).tolist()}, "
             f"collisions {collisions.tolist()}, {'all at goal' if result.done else 'step limit'}")
        records.append(record)
    return records


def run_demo(game: Game, episodes: int, seed: int, echo: Callable[[str], None] = print) -> List[dict]:
    episodes = check_int("episodes", episodes, minimum=1, maximum=MAX_DEMO_EPISODES)  # before anything is shown
    echo(f"{game!r}\n{render(game.layout)}\n")
    return random_episodes(game, episodes, seed, echo)
