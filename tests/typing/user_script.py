"""A user's script, type-checked with ``mypy --strict`` by tests/test_typing.py (and run by it).

It builds a game from a name and from a layout path, steps it, trains DDL, reads the summary
and steps a VectorGame: what a user writes, with the types the package declares.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List

import numpy as np
import numpy.typing as npt

import sparsecoord
from sparsecoord import Game, Param, RunResult, StepResult, VectorGame, VectorStep


def play(game: Game, seed: int) -> float:
    """One episode of alternating moves; the total reward of agent 1."""
    states: npt.NDArray[np.int64] = game.reset(seed=seed)
    total = 0.0
    for t in range(20):
        actions: List[int] = [t % 4 for _ in range(game.n_agents)]
        result: StepResult = game.step(actions)
        total += float(result.rewards[0])
        states = result.states
        if result.done or result.truncated:
            break
    assert states.shape == (game.n_agents,)
    return total


def main() -> None:
    game = sparsecoord.make_game("ISR", rho=0.8, sigma=-10.0, reward_model="action", collisions="default",
                                 reset="previous", max_steps=500)
    layout: Path = Path(sparsecoord.__file__).parent  # replaced below by a registered map's file
    layout = sparsecoord.registry().games["TTG"].path
    from_path = sparsecoord.make_game(layout, rho=1.0)
    play(from_path, seed=1)
    game.step(np.array([1, 3], dtype=np.int64))
    game.step((0, 2))
    solo = game.solo_model(0)
    assert solo.transition.ndim == 3 and solo.terminal.dtype == np.bool_

    run: RunResult = sparsecoord.train("ddl", game, seed=0, episodes=50, eval_episodes=10, tau=0.2)
    summary: Dict[str, Any] = run.summary
    arps: List[float] = summary["arps"]
    assert len(arps) == game.n_agents
    curve: npt.NDArray[Any] = run.curves["arps"]
    assert curve.shape == (50, game.n_agents)
    sparsecoord.train("cq", layout, episodes=5, eval_episodes=1)  # a path works too

    envs = VectorGame(game, 8)
    envs.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(10):
        step: VectorStep = envs.step(rng.integers(4, size=(envs.n_envs, envs.n_agents)))
        ended: npt.NDArray[np.bool_] = step.done | step.truncated
        assert ended.shape == (envs.n_envs,)
    vector = sparsecoord.make_vector_game("TTG", 4, rho=0.8, unilateral=True)
    assert vector.states.shape == (4, 2)

    kinds = [Param("steps", 3, "int", "a count", low=1), Param("mode", "a", "choice", "a mode", choices=("a", "b"))]
    assert [p.kind for p in kinds] == ["int", "choice"]
    print("ok", run.learner, [round(x, 3) for x in arps])


def _rejected_by_the_checker() -> None:
    """Never called: each line is a type error that --strict must report (an ignore it did not
    need is itself an error under --warn-unused-ignores), so the types stay precise."""
    sparsecoord.make_game("ISR", reward_model="paid")  # type: ignore[arg-type]
    sparsecoord.make_game("ISR", collisions="sometimes")  # type: ignore[arg-type]
    sparsecoord.make_game("ISR", reset="origin")  # type: ignore[arg-type]
    sparsecoord.make_game("ISR", rho_typo=0.5)  # type: ignore[call-arg]
    sparsecoord.make_game(3)  # type: ignore[arg-type]
    sparsecoord.make_game("ISR").step([0.5, 1.0])  # type: ignore[list-item]
    sparsecoord.make_game("ISR").step("up")  # type: ignore[arg-type]
    Param("x", 1, "integer", "")  # type: ignore[arg-type]
    sparsecoord.train(3, "ISR")  # type: ignore[arg-type]


if __name__ == "__main__":
    main()
